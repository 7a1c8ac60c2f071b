//! The exported symbols have exactly the types of the official FMI 2.0 headers
//! (`fmi2FunctionTypes.h`, as rendered by fmi-sys's bindgen): a mismatch fails to
//! compile. Also checks that `export_fmu!` expands for a model.

mod toy;

use fmi_sys::fmi2 as h;

use toy::Toy;
fmu_export::export_fmu!(Toy);
use fmi2_exports::*;

#[test]
fn exported_functions_match_the_fmi2_headers() {
    // Each binding coerces our function item to the header's function-pointer type.
    let _: h::fmi2GetTypesPlatformTYPE = Some(fmi2GetTypesPlatform);
    let _: h::fmi2GetVersionTYPE = Some(fmi2GetVersion);
    let _: h::fmi2SetDebugLoggingTYPE = Some(fmi2SetDebugLogging);
    let _: h::fmi2FreeInstanceTYPE = Some(fmi2FreeInstance);
    let _: h::fmi2SetupExperimentTYPE = Some(fmi2SetupExperiment);
    let _: h::fmi2EnterInitializationModeTYPE = Some(fmi2EnterInitializationMode);
    let _: h::fmi2ExitInitializationModeTYPE = Some(fmi2ExitInitializationMode);
    let _: h::fmi2TerminateTYPE = Some(fmi2Terminate);
    let _: h::fmi2ResetTYPE = Some(fmi2Reset);
    let _: h::fmi2GetRealTYPE = Some(fmi2GetReal);
    let _: h::fmi2GetIntegerTYPE = Some(fmi2GetInteger);
    let _: h::fmi2GetBooleanTYPE = Some(fmi2GetBoolean);
    let _: h::fmi2GetStringTYPE = Some(fmi2GetString);
    let _: h::fmi2SetRealTYPE = Some(fmi2SetReal);
    let _: h::fmi2SetIntegerTYPE = Some(fmi2SetInteger);
    let _: h::fmi2SetBooleanTYPE = Some(fmi2SetBoolean);
    let _: h::fmi2SetStringTYPE = Some(fmi2SetString);
    let _: h::fmi2GetFMUstateTYPE = Some(fmi2GetFMUstate);
    let _: h::fmi2SetFMUstateTYPE = Some(fmi2SetFMUstate);
    let _: h::fmi2FreeFMUstateTYPE = Some(fmi2FreeFMUstate);
    let _: h::fmi2SerializedFMUstateSizeTYPE = Some(fmi2SerializedFMUstateSize);
    let _: h::fmi2SerializeFMUstateTYPE = Some(fmi2SerializeFMUstate);
    let _: h::fmi2DeSerializeFMUstateTYPE = Some(fmi2DeSerializeFMUstate);
    let _: h::fmi2GetDirectionalDerivativeTYPE = Some(fmi2GetDirectionalDerivative);
    let _: h::fmi2SetRealInputDerivativesTYPE = Some(fmi2SetRealInputDerivatives);
    let _: h::fmi2GetRealOutputDerivativesTYPE = Some(fmi2GetRealOutputDerivatives);
    let _: h::fmi2DoStepTYPE = Some(fmi2DoStep);
    let _: h::fmi2CancelStepTYPE = Some(fmi2CancelStep);
    let _: h::fmi2GetStatusTYPE = Some(fmi2GetStatus);
    let _: h::fmi2GetRealStatusTYPE = Some(fmi2GetRealStatus);
    let _: h::fmi2GetIntegerStatusTYPE = Some(fmi2GetIntegerStatus);
    let _: h::fmi2GetBooleanStatusTYPE = Some(fmi2GetBooleanStatus);
    let _: h::fmi2GetStringStatusTYPE = Some(fmi2GetStringStatus);
    // fmi2Instantiate takes our own `fmi2CallbackFunctions`; it is checked through the
    // struct's layout below, then the function type with the header's struct.
    let ours: unsafe extern "C" fn(
        h::fmi2String,
        h::fmi2Type,
        h::fmi2String,
        h::fmi2String,
        *const fmu_export::ffi::fmi2CallbackFunctions,
        h::fmi2Boolean,
        h::fmi2Boolean,
    ) -> h::fmi2Component = fmi2Instantiate;
    let _ = ours;
}

#[test]
fn callback_struct_has_the_header_layout() {
    use std::mem::{align_of, offset_of, size_of};
    type Ours = fmu_export::ffi::fmi2CallbackFunctions;
    type Theirs = h::fmi2CallbackFunctions;
    assert_eq!(size_of::<Ours>(), size_of::<Theirs>());
    assert_eq!(align_of::<Ours>(), align_of::<Theirs>());
    assert_eq!(offset_of!(Ours, logger), offset_of!(Theirs, logger));
    assert_eq!(
        offset_of!(Ours, allocateMemory),
        offset_of!(Theirs, allocateMemory)
    );
    assert_eq!(offset_of!(Ours, freeMemory), offset_of!(Theirs, freeMemory));
    assert_eq!(
        offset_of!(Ours, stepFinished),
        offset_of!(Theirs, stepFinished)
    );
    assert_eq!(
        offset_of!(Ours, componentEnvironment),
        offset_of!(Theirs, componentEnvironment)
    );
}

#[test]
fn inquiry_functions_answer_as_the_standard_requires() {
    // SAFETY: the returned pointers are static NUL-terminated strings.
    let (platform, version) = unsafe {
        (
            std::ffi::CStr::from_ptr(fmi2GetTypesPlatform()),
            std::ffi::CStr::from_ptr(fmi2GetVersion()),
        )
    };
    assert_eq!(platform.to_str(), Ok("default"));
    assert_eq!(version.to_str(), Ok("2.0"));
}
