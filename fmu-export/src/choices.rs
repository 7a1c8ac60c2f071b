//! `declare_choices!`: an Integer parameter's choices declared once, as the enum the
//! model matches on and the table its declaration lists (`.choices(Enum::CHOICES)`),
//! so that the two cannot disagree.

use crate::model::{Choice, choice_list};

/// A value that is none of an enum's choices (what `TryFrom<i32>` of a
/// [`declare_choices!`] enum refuses).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct UnknownChoice {
    /// The refused value.
    pub value: i32,
    /// The enum's choices.
    pub allowed: &'static [Choice],
}

impl std::fmt::Display for UnknownChoice {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} is not a choice; allowed values: {}",
            self.value,
            choice_list(self.allowed)
        )
    }
}

impl std::error::Error for UnknownChoice {}

/// Declare the choices of an Integer parameter once: the enum (attributes and doc
/// comments as written), its table `Enum::CHOICES` of (value, name, meaning) for
/// `.choices(…)` in [`declare_variables!`](crate::declare_variables), and
/// `TryFrom<i32>`, which refuses any other value with an [`UnknownChoice`].
///
/// ```
/// fmu_export::declare_choices! {
///     /// Where the DNI comes from.
///     #[derive(Clone, Copy, Debug, PartialEq, Eq)]
///     pub enum SkySource {
///         /// Clear-sky model.
///         ClearSky = 1 => "clear_sky", "clear-sky DNI";
///         /// The `dni_in` input.
///         Input = 2 => "input", "DNI from the dni_in input";
///     }
/// }
/// assert_eq!(SkySource::try_from(2), Ok(SkySource::Input));
/// assert_eq!(SkySource::CHOICES[0], (1, "clear_sky", "clear-sky DNI"));
/// assert!(SkySource::try_from(3).is_err());
/// ```
#[macro_export]
macro_rules! declare_choices {
    (
        $(#[$meta:meta])*
        $vis:vis enum $name:ident {
            $(
                $(#[$vmeta:meta])*
                $variant:ident = $value:literal => $label:literal, $meaning:literal;
            )+
        }
    ) => {
        $(#[$meta])*
        $vis enum $name {
            $( $(#[$vmeta])* $variant = $value, )+
        }

        impl $name {
            /// The choices, in declaration order: value, name and meaning (the model
            /// description lists them in the variable's description).
            $vis const CHOICES: &'static [$crate::Choice] = &[ $( ($value, $label, $meaning), )+ ];
        }

        impl ::core::convert::TryFrom<i32> for $name {
            type Error = $crate::UnknownChoice;

            fn try_from(value: i32) -> ::core::result::Result<Self, Self::Error> {
                match value {
                    $( $value => Ok(Self::$variant), )+
                    _ => Err($crate::UnknownChoice { value, allowed: Self::CHOICES }),
                }
            }
        }
    };
}

#[cfg(test)]
mod tests {
    use super::UnknownChoice;

    crate::declare_choices! {
        /// A test enum whose values are not its positions.
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        enum Rule {
            /// The first.
            Capture = 1 => "capture", "the first rule";
            /// The second.
            Located = 3 => "located", "the second rule";
        }
    }

    #[test]
    fn one_list_gives_the_enum_its_table_and_the_conversion() {
        assert_eq!(
            Rule::CHOICES,
            &[
                (1, "capture", "the first rule"),
                (3, "located", "the second rule")
            ]
        );
        assert_eq!(Rule::Capture as i32, 1);
        assert_eq!(Rule::Located as i32, 3);
        for &(value, _, _) in Rule::CHOICES {
            assert_eq!(Rule::try_from(value).map(|r| r as i32), Ok(value));
        }
        let refused = Rule::try_from(2);
        assert_eq!(
            refused,
            Err(UnknownChoice {
                value: 2,
                allowed: Rule::CHOICES
            })
        );
        assert_eq!(
            refused.unwrap_err().to_string(),
            "2 is not a choice; allowed values: 1 (capture), 3 (located)"
        );
    }
}
