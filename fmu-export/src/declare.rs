//! [`declare_variables!`]: every variable of a model declared once.

/// Declare a model's variables, each once, and get from that one declaration:
///
/// - the struct field (its doc comment, its type) and its `Default` (the start value);
/// - the value-reference constant `vr::NAME`;
/// - the row of the table `VARIABLES` that `fmi2Get*`/`fmi2Set*`, start values,
///   the single-variable bounds check and the generated `modelDescription.xml` all read,
///   with a getter and setter on that field (nobody writes the field's name twice);
/// - the variable's description, which is the field's doc comment.
///
/// ```ignore
/// fmu_export::declare_variables! {
///     model Plant;
///     /// Inputs, held over a communication step.
///     #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
///     pub struct PlantInputs at (inputs) {
///         /// Commanded tilt rate (velocity-servo set point)
///         U_CMD = 1 => u_cmd: f64 = 0.0, "u_cmd" .unit("deg/s").range(-1e3, 1e3).input();
///     }
///     computed {
///         /// Mode switches so far
///         SWITCHES = 304 => i32 |m| m.switches(), "switches" .output();
///     }
/// }
/// ```
///
/// A field row is `CONST = vr => field: type [= start], "fmi.name" .builder()…;` with
/// `type` one of `f64`, `i32`, `bool`, `String` (its start a string literal:
/// `file: String = ""`); the struct lives at the given path from the
/// model, in parentheses (`at (inputs)`, `at (params.mech)`). The builder calls are those of
/// [`Variable`](crate::Variable) (`.unit`, `.range`, `.above`, `.choices`, `.parameter`,
/// `.input`, `.output`, …); `.output()` and `.calculated_parameter()` drop the setter.
/// A start value goes into the model description exactly when one is declared.
/// Read-only variables that are not a field (a value derived on request) go in the
/// optional `computed` block: `CONST = vr => type getter, "name" .builder()…;`.
/// Rows appear in the table in declaration order; keep it sorted by value reference.
/// The structs are `pub` (their fields are the model's interface).
#[macro_export]
macro_rules! declare_variables {
    (
        model $model:ty;
        $(
            $(#[$smeta:meta])*
            pub struct $sname:ident at $place:tt {
                $(
                    $(#[doc = $doc:literal])*
                    $konst:ident = $vr:literal => $field:ident : $ty:ident $(= $start:expr)?,
                        $name:literal $(. $meth:ident ( $($arg:expr),* ))* ;
                )*
            }
        )*
        $(
            computed {
                $(
                    $(#[doc = $cdoc:literal])*
                    $ckonst:ident = $cvr:literal => $cty:ident $get:expr,
                        $cname:literal $(. $cmeth:ident ( $($carg:expr),* ))* ;
                )*
            }
        )?
    ) => {
        $(
            $(#[$smeta])*
            pub struct $sname {
                $(
                    $(#[doc = $doc])*
                    pub $field: $ty,
                )*
            }

            impl ::core::default::Default for $sname {
                /// The declared start values.
                fn default() -> Self {
                    Self {
                        $( $field: $crate::declare_variables!(@default $ty $(, $start)?), )*
                    }
                }
            }
        )*

        /// Value references, as declared: explicit, so that reordering or regrouping
        /// declarations never renumbers a variable.
        pub mod vr {
            $( $(
                #[doc = concat!("`", $name, "`")]
                pub const $konst: u32 = $vr;
            )* )*
            $( $(
                #[doc = concat!("`", $cname, "`")]
                pub const $ckonst: u32 = $cvr;
            )* )?
        }

        /// The value of every Real the model computes (outputs, calculated parameters,
        /// locals: the rows the export layer holds after each step), in table order,
        /// into `out`: what [`FmuModel::computed_reals`]($crate::FmuModel::computed_reals)
        /// returns, the table's getters inlined into one function rather than called
        /// one by one through their pointers. Which rows those are is decided at
        /// compile time from each row's own declaration.
        // The getters are the table's own closures, called where they are written.
        #[allow(unused_assignments, unused_variables, unused_mut, clippy::redundant_closure_call)]
        pub fn computed_reals(m: &$model, out: &mut [f64]) {
            let mut slot = 0;
            $( $(
                $crate::declare_variables!(@real $ty, out, slot, m, $place, $field,
                    $crate::declare_variables!(@field $ty, $model, vr::$konst, $name,
                        $place, $field)
                    $(.$meth($($arg),*))*);
            )* )*
            $( $(
                $crate::declare_variables!(@computed_real $cty, $model, out, slot, m, $get,
                    $crate::declare_variables!(@computed $cty, $model, vr::$ckonst, $cname, $get)
                    $(.$cmeth($($carg),*))*);
            )* )?
        }

        /// The variable table, in declaration order (sorted by value reference).
        pub static VARIABLES: &[$crate::Variable<$model>] = &[
            $( $(
                $crate::declare_variables!(@start $ty,
                    $crate::declare_variables!(@field $ty, $model, vr::$konst, $name,
                        $place, $field)
                    .describe(concat!($($doc),*))
                    $(, $start)?)
                $(.$meth($($arg),*))*,
            )* )*
            $( $(
                $crate::declare_variables!(@computed $cty, $model, vr::$ckonst, $cname, $get)
                    .describe(concat!($($cdoc),*))
                    $(.$cmeth($($carg),*))*,
            )* )?
        ];
    };

    (@real f64, $out:ident, $slot:ident, $m:ident, ($($at:tt)*), $field:ident, $row:expr) => {{
        const COMPUTED: bool = $row.is_computed_real();
        if COMPUTED {
            $out[$slot] = $m.$($at)*.$field;
            $slot += 1;
        }
    }};
    (@real $ty:ident, $out:ident, $slot:ident, $m:ident, $place:tt, $field:ident, $row:expr) => {};
    (@computed_real f64, $model:ty, $out:ident, $slot:ident, $m:ident, $get:expr, $row:expr) => {{
        const COMPUTED: bool = $row.is_computed_real();
        if COMPUTED {
            // The table's own type for the getter (its closures leave the argument's
            // type to it); a known function, so the call is direct and inlined.
            let get: fn(&$model) -> f64 = $get;
            $out[$slot] = get($m);
            $slot += 1;
        }
    }};
    (@computed_real $ty:ident, $model:ty, $out:ident, $slot:ident, $m:ident, $get:expr,
        $row:expr) => {};

    (@default $ty:ident) => { <$ty as ::core::default::Default>::default() };
    (@default String, $start:expr) => { ::std::string::String::from($start) };
    (@default $ty:ident, $start:expr) => { $start };

    (@start $ty:ident, $row:expr) => { $row };
    (@start f64, $row:expr, $start:expr) => { $row.start($start) };
    (@start i32, $row:expr, $start:expr) => { $row.start_int($start) };
    (@start bool, $row:expr, $start:expr) => { $row.start_bool($start) };
    (@start String, $row:expr, $start:expr) => { $row.start_str($start) };

    (@field f64, $model:ty, $vr:expr, $name:literal, ($($at:tt)*), $field:ident) => {
        $crate::Variable::<$model>::real($vr, $name, |m: &$model| m.$($at)*.$field)
            .set_real(|m: &mut $model, v: f64| m.$($at)*.$field = v)
    };
    (@field i32, $model:ty, $vr:expr, $name:literal, ($($at:tt)*), $field:ident) => {
        $crate::Variable::<$model>::integer($vr, $name, |m: &$model| m.$($at)*.$field)
            .set_int(|m: &mut $model, v: i32| m.$($at)*.$field = v)
    };
    (@field bool, $model:ty, $vr:expr, $name:literal, ($($at:tt)*), $field:ident) => {
        $crate::Variable::<$model>::boolean($vr, $name, |m: &$model| m.$($at)*.$field)
            .set_bool(|m: &mut $model, v: bool| m.$($at)*.$field = v)
    };

    (@field String, $model:ty, $vr:expr, $name:literal, ($($at:tt)*), $field:ident) => {
        $crate::Variable::<$model>::string($vr, $name, |m: &$model| m.$($at)*.$field.as_str())
            .set_str(|m: &mut $model, v: &str| m.$($at)*.$field = v.into())
    };

    (@computed f64, $model:ty, $vr:expr, $name:literal, $get:expr) => {
        $crate::Variable::<$model>::real($vr, $name, $get)
    };
    (@computed i32, $model:ty, $vr:expr, $name:literal, $get:expr) => {
        $crate::Variable::<$model>::integer($vr, $name, $get)
    };
    (@computed bool, $model:ty, $vr:expr, $name:literal, $get:expr) => {
        $crate::Variable::<$model>::boolean($vr, $name, $get)
    };
    (@computed String, $model:ty, $vr:expr, $name:literal, $get:expr) => {
        $crate::Variable::<$model>::string($vr, $name, $get)
    };
}
