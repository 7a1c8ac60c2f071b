//! fmi3GetVersion, instantiation, fmi3FreeInstance, fmi3SetDebugLogging and the calls
//! without arguments. Each `unsafe fn` keeps the contract of [`super`].

use super::*;

/// `fmi3GetVersion`.
pub fn get_version() -> *const c_char {
    c"3.0".as_ptr()
}

/// `fmi3InstantiateCoSimulation`.
///
/// # Safety
/// Strings are NULL or NUL-terminated; `logMessage` with `instanceEnvironment` stays
/// valid for the instance's lifetime (module contract).
#[allow(clippy::too_many_arguments)] // the signature of fmi3InstantiateCoSimulation
pub unsafe fn instantiate_co_simulation<M: FmuModel>(
    fmu: Fmu,
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    _event_mode_used: fmi3Boolean,
    _early_return_allowed: fmi3Boolean,
    _required_intermediate_variables: *const fmi3ValueReference,
    n_required_intermediate_variables: usize,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    _intermediate_update: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    let body = || -> fmi3Instance {
        let clog = C3Logger {
            callback: log_message,
            env: instance_environment,
        };
        let string = |p: fmi3String| {
            // SAFETY: NULL or a NUL-terminated string (module contract).
            (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) })
        };
        let name: CString = string(instance_name)
            .map(CStr::to_owned)
            .unwrap_or_default();
        let refuse = |why: String| {
            clog.log(
                &name,
                Status::Error,
                "logStatusError",
                &format!("fmi3InstantiateCoSimulation: {why}"),
            );
            std::ptr::null_mut()
        };
        if name.is_empty() {
            return refuse("instanceName is NULL or empty".into());
        }
        match string(instantiation_token) {
            Some(g) if g.to_bytes() == fmu.guid.as_bytes() => {}
            Some(g) => {
                let g = g.to_string_lossy();
                return refuse(format!(
                    "instantiationToken {g} does not match this FMU's {}",
                    fmu.guid
                ));
            }
            None => return refuse("instantiationToken is NULL".into()),
        }
        if n_required_intermediate_variables > 0 {
            return refuse(format!(
                "{n_required_intermediate_variables} requiredIntermediateVariables: this FMU \
                 provides no intermediate update (providesIntermediateUpdate=\"false\")"
            ));
        }
        // eventModeUsed needs no refusal: the FMU never asks for event handling
        // (eventHandlingNeeded is always false), so Event Mode is never entered.
        let resources = string(resource_path).map(CStr::to_bytes);
        let instance =
            Instance::<M>::new(&name, Box::new(clog), logging_on).with_resource_location(resources);
        let comp = Box::new(Component {
            tag: fmu.tag,
            instance,
        });
        Box::into_raw(comp).cast()
    };
    catch_unwind(AssertUnwindSafe(body)).unwrap_or(std::ptr::null_mut())
}

/// `fmi3InstantiateModelExchange` and `fmi3InstantiateScheduledExecution`: this FMU
/// implements neither interface, so no instance, and the importer's logger says why.
///
/// # Safety
/// As [`instantiate_co_simulation`].
pub unsafe fn instantiate_other(
    func: &'static str,
    instance_name: fmi3String,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    let _ = catch_unwind(|| {
        let clog = C3Logger {
            callback: log_message,
            env: instance_environment,
        };
        let name = if instance_name.is_null() {
            CString::default()
        } else {
            // SAFETY: a NUL-terminated string (module contract).
            unsafe { CStr::from_ptr(instance_name) }.to_owned()
        };
        clog.log(
            &name,
            Status::Error,
            "logStatusError",
            &format!(
                "{func}: this FMU implements co-simulation only (its description has no \
                 ModelExchange or ScheduledExecution element); use fmi3InstantiateCoSimulation"
            ),
        );
    });
    std::ptr::null_mut()
}

/// `fmi3FreeInstance`: NULL is ignored (as fmi2FreeInstance: one component layout).
///
/// # Safety
/// `c` is NULL or a live instance (module contract); it is dangling afterwards.
pub unsafe fn free_instance<M: FmuModel>(fmu: Fmu, c: fmi3Instance) {
    // SAFETY: the same contract as fmi2FreeInstance.
    unsafe { crate::ffi::free_instance::<M>(fmu, c) }
}

/// `fmi3SetDebugLogging` (fmi2SetDebugLogging's work; its messages are renamed by this
/// face's logger).
///
/// # Safety
/// Module contract; `categories` valid for `n` strings.
pub unsafe fn set_debug_logging<M: FmuModel>(
    fmu: Fmu,
    c: fmi3Instance,
    logging_on: fmi3Boolean,
    n: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    // SAFETY: the same contract as fmi2SetDebugLogging (fmi3String is fmi2String).
    unsafe { crate::ffi::set_debug_logging::<M>(fmu, c, i32::from(logging_on), n, categories) }
}

/// `fmi3EnterInitializationMode`: FMI 2.0's fmi2SetupExperiment and
/// fmi2EnterInitializationMode in one call (the tolerance is not used: the
/// integrators are fixed-step).
///
/// # Safety
/// Module contract.
pub unsafe fn enter_initialization_mode<M: FmuModel>(
    fmu: Fmu,
    c: fmi3Instance,
    _tolerance_defined: fmi3Boolean,
    _tolerance: fmi3Float64,
    start_time: fmi3Float64,
    stop_time_defined: fmi3Boolean,
    stop_time: fmi3Float64,
) -> fmi3Status {
    const F: &str = "fmi3EnterInitializationMode";
    // SAFETY: module contract.
    unsafe {
        with_instance::<M>(c, F, fmu, |inst| {
            if let Err(s) =
                inst.setup_experiment(start_time, stop_time_defined.then_some(stop_time))
            {
                return s as fmi3Status;
            }
            status(inst.enter_initialization_mode())
        })
    }
}

/// `fmi3ExitInitializationMode`, `fmi3Terminate`, `fmi3Reset`.
///
/// # Safety
/// Module contract.
pub unsafe fn simple<M: FmuModel>(fmu: Fmu, c: fmi3Instance, f: Function) -> fmi3Status {
    let func = f.name();
    // SAFETY: module contract.
    unsafe {
        with_instance::<M>(c, func, fmu, |inst| match f {
            Function::ExitInitializationMode => match inst.exit_initialization_mode() {
                Ok(s) | Err(s) => s as fmi3Status,
            },
            Function::Terminate => status(inst.terminate()),
            Function::Reset => {
                inst.reset();
                OK
            }
            _ => inst.fail(func, "is not a function without arguments") as fmi3Status,
        })
    }
}
