//! Inquiry and instance lifetime: version, platform, fmi2Instantiate,
//! fmi2FreeInstance, fmi2SetDebugLogging, fmi2SetupExperiment and the calls without
//! arguments.
//!
//! # Safety
//! Every `unsafe fn` here relies on the contract in the docs of the parent module
//! ("module contract").

use super::*;

/// `fmi2GetTypesPlatform`.
pub fn get_types_platform() -> *const c_char {
    c"default".as_ptr()
}

/// `fmi2GetVersion`.
pub fn get_version() -> *const c_char {
    c"2.0".as_ptr()
}

/// `fmi2Instantiate`.
///
/// # Safety
/// Pointers are NULL or valid NUL-terminated strings / a valid callback struct that
/// outlives the instance (module contract).
#[allow(clippy::too_many_arguments)] // the signature of fmi2Instantiate, plus the GUID
pub unsafe fn instantiate<M: FmuModel>(
    fmu: Fmu,
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let body = || -> fmi2Component {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        // SAFETY: checked non-NULL; module contract says it is valid.
        let functions = unsafe { &*functions };
        let Some(logger) = functions.logger else {
            return std::ptr::null_mut();
        };
        let clog = CLogger {
            logger,
            env: functions.componentEnvironment,
        };
        let string = |p: fmi2String| {
            // SAFETY: NULL or a NUL-terminated string (module contract).
            (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) })
        };
        // Kept byte for byte: a name need not be UTF-8, and the master gets it back
        // in every log message as it gave it.
        let name: CString = string(instance_name)
            .map(CStr::to_owned)
            .unwrap_or_default();
        let refuse = |why: String| {
            clog.log(
                &name,
                Status::Error,
                "logStatusError",
                &format!("fmi2Instantiate: {why}"),
            );
            std::ptr::null_mut()
        };
        if name.is_empty() {
            return refuse("instanceName is NULL or empty".into());
        }
        if fmu_type != FMI2_CO_SIMULATION {
            return refuse(format!(
                "fmuType = {fmu_type}: this FMU supports co-simulation (fmi2CoSimulation = 1) only"
            ));
        }
        match string(fmu_guid) {
            Some(g) if g.to_bytes() == fmu.guid.as_bytes() => {}
            Some(g) => {
                let g = g.to_string_lossy();
                return refuse(format!("GUID {g} does not match this FMU's {}", fmu.guid));
            }
            None => return refuse("fmuGUID is NULL".into()),
        }
        // Decoded now, kept with the reason if there is no folder: only a model that
        // needs one fails, and its message then says what is wrong.
        let resources = string(resource_location).map(CStr::to_bytes);
        let instance = Instance::<M>::new(&name, Box::new(clog), logging_on != 0)
            .with_resource_location(resources);
        let comp = Box::new(Component {
            tag: fmu.tag,
            instance,
        });
        Box::into_raw(comp).cast()
    };
    catch_unwind(AssertUnwindSafe(body)).unwrap_or(std::ptr::null_mut())
}

/// `fmi2FreeInstance`: NULL is ignored.
///
/// # Safety
/// `c` is NULL or a live component (module contract); it is dangling afterwards.
pub unsafe fn free_instance<M: FmuModel>(fmu: Fmu, c: fmi2Component) {
    if c.is_null() {
        return;
    }
    let comp = c.cast::<Component<M>>();
    // SAFETY: module contract.
    if unsafe { (*comp).tag } != fmu.tag {
        return;
    }
    // SAFETY: the box was created by `instantiate` and the master frees it once.
    // Clear the tag first so that a double free of the same pointer is more likely
    // to be caught by the tag check than to corrupt memory. Dropping the instance
    // frees every FMU state it still holds for the master.
    let _ = catch_unwind(AssertUnwindSafe(|| unsafe {
        (*comp).tag = 0;
        drop(Box::from_raw(comp));
    }));
}

/// `fmi2SetDebugLogging`.
///
/// # Safety
/// Module contract; `categories` valid for `n` strings.
pub unsafe fn set_debug_logging<M: FmuModel>(
    fmu: Fmu,
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    const F: &str = "fmi2SetDebugLogging";
    // SAFETY: module contract.
    unsafe {
        with_instance::<M>(c, F, fmu, |inst| {
            let Some(cats) = slice(categories, n) else {
                return null_arg(inst, F, "categories");
            };
            let mut names = Vec::with_capacity(n);
            for &p in cats {
                if p.is_null() {
                    return null_arg(inst, F, "a category");
                }
                names.push(CStr::from_ptr(p).to_string_lossy().into_owned());
            }
            let refs: Vec<&str> = names.iter().map(String::as_str).collect();
            match inst.set_debug_logging(logging_on != 0, &refs) {
                Ok(s) | Err(s) => s as fmi2Status,
            }
        })
    }
}

/// `fmi2SetupExperiment`.
///
/// # Safety
/// Module contract.
pub unsafe fn setup_experiment<M: FmuModel>(
    fmu: Fmu,
    c: fmi2Component,
    _tolerance_defined: fmi2Boolean,
    _tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    // SAFETY: module contract.
    unsafe {
        with_instance::<M>(c, "fmi2SetupExperiment", fmu, |inst| {
            status(inst.setup_experiment(start_time, (stop_time_defined != 0).then_some(stop_time)))
        })
    }
}

/// `fmi2EnterInitializationMode`, `fmi2ExitInitializationMode`, `fmi2Terminate`,
/// `fmi2Reset`: no arguments beyond the component.
///
/// # Safety
/// Module contract.
pub unsafe fn simple<M: FmuModel>(fmu: Fmu, c: fmi2Component, call: SimpleCall) -> fmi2Status {
    // SAFETY: module contract.
    unsafe {
        with_instance::<M>(c, call.name(), fmu, |inst| match call {
            SimpleCall::EnterInitializationMode => status(inst.enter_initialization_mode()),
            SimpleCall::ExitInitializationMode => match inst.exit_initialization_mode() {
                Ok(s) | Err(s) => s as fmi2Status,
            },
            SimpleCall::Terminate => status(inst.terminate()),
            SimpleCall::Reset => {
                inst.reset();
                Status::Ok as fmi2Status
            }
        })
    }
}

/// The calls served by [`simple`].
#[derive(Debug, Clone, Copy)]
pub enum SimpleCall {
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
}

impl SimpleCall {
    fn name(self) -> &'static str {
        match self {
            SimpleCall::EnterInitializationMode => "fmi2EnterInitializationMode",
            SimpleCall::ExitInitializationMode => "fmi2ExitInitializationMode",
            SimpleCall::Terminate => "fmi2Terminate",
            SimpleCall::Reset => "fmi2Reset",
        }
    }
}
