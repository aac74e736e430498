//! Compile-time check of every exported function against the types that
//! bindgen made from the standard's fmi2Functions.h (crate fmi-sys): a
//! mismatch fails to compile.

use std::mem::{align_of, offset_of, size_of};

use fmi2_export::fmi2 as types;
use fmi_sys::fmi2 as h;
use vshp::exports as abi;

const _: h::fmi2GetTypesPlatformTYPE = Some(abi::fmi2GetTypesPlatform);
const _: h::fmi2GetVersionTYPE = Some(abi::fmi2GetVersion);
const _: h::fmi2SetDebugLoggingTYPE = Some(abi::fmi2SetDebugLogging);
const _: h::fmi2FreeInstanceTYPE = Some(abi::fmi2FreeInstance);
const _: h::fmi2SetupExperimentTYPE = Some(abi::fmi2SetupExperiment);
const _: h::fmi2EnterInitializationModeTYPE = Some(abi::fmi2EnterInitializationMode);
const _: h::fmi2ExitInitializationModeTYPE = Some(abi::fmi2ExitInitializationMode);
const _: h::fmi2TerminateTYPE = Some(abi::fmi2Terminate);
const _: h::fmi2ResetTYPE = Some(abi::fmi2Reset);
const _: h::fmi2GetRealTYPE = Some(abi::fmi2GetReal);
const _: h::fmi2GetIntegerTYPE = Some(abi::fmi2GetInteger);
const _: h::fmi2GetBooleanTYPE = Some(abi::fmi2GetBoolean);
const _: h::fmi2GetStringTYPE = Some(abi::fmi2GetString);
const _: h::fmi2SetRealTYPE = Some(abi::fmi2SetReal);
const _: h::fmi2SetIntegerTYPE = Some(abi::fmi2SetInteger);
const _: h::fmi2SetBooleanTYPE = Some(abi::fmi2SetBoolean);
const _: h::fmi2SetStringTYPE = Some(abi::fmi2SetString);
const _: h::fmi2GetFMUstateTYPE = Some(abi::fmi2GetFMUstate);
const _: h::fmi2SetFMUstateTYPE = Some(abi::fmi2SetFMUstate);
const _: h::fmi2FreeFMUstateTYPE = Some(abi::fmi2FreeFMUstate);
const _: h::fmi2SerializedFMUstateSizeTYPE = Some(abi::fmi2SerializedFMUstateSize);
const _: h::fmi2SerializeFMUstateTYPE = Some(abi::fmi2SerializeFMUstate);
const _: h::fmi2DeSerializeFMUstateTYPE = Some(abi::fmi2DeSerializeFMUstate);
const _: h::fmi2GetDirectionalDerivativeTYPE = Some(abi::fmi2GetDirectionalDerivative);
const _: h::fmi2SetRealInputDerivativesTYPE = Some(abi::fmi2SetRealInputDerivatives);
const _: h::fmi2GetRealOutputDerivativesTYPE = Some(abi::fmi2GetRealOutputDerivatives);
const _: h::fmi2DoStepTYPE = Some(abi::fmi2DoStep);
const _: h::fmi2CancelStepTYPE = Some(abi::fmi2CancelStep);
const _: h::fmi2GetStatusTYPE = Some(abi::fmi2GetStatus);
const _: h::fmi2GetRealStatusTYPE = Some(abi::fmi2GetRealStatus);
const _: h::fmi2GetIntegerStatusTYPE = Some(abi::fmi2GetIntegerStatus);
const _: h::fmi2GetBooleanStatusTYPE = Some(abi::fmi2GetBooleanStatus);
const _: h::fmi2GetStringStatusTYPE = Some(abi::fmi2GetStringStatus);
// Model Exchange.
const _: h::fmi2EnterEventModeTYPE = Some(abi::fmi2EnterEventMode);
const _: h::fmi2EnterContinuousTimeModeTYPE = Some(abi::fmi2EnterContinuousTimeMode);
const _: h::fmi2CompletedIntegratorStepTYPE = Some(abi::fmi2CompletedIntegratorStep);
const _: h::fmi2SetTimeTYPE = Some(abi::fmi2SetTime);
const _: h::fmi2SetContinuousStatesTYPE = Some(abi::fmi2SetContinuousStates);
const _: h::fmi2GetEventIndicatorsTYPE = Some(abi::fmi2GetEventIndicators);
const _: h::fmi2GetContinuousStatesTYPE = Some(abi::fmi2GetContinuousStates);
const _: h::fmi2GetDerivativesTYPE = Some(abi::fmi2GetDerivatives);
const _: h::fmi2GetNominalsOfContinuousStatesTYPE = Some(abi::fmi2GetNominalsOfContinuousStates);

/// fmi2NewDiscreteStates takes our own `fmi2EventInfo`: its other argument
/// is checked here and the struct's layout below.
const _: unsafe extern "C" fn(h::fmi2Component, *mut types::fmi2EventInfo) -> h::fmi2Status =
    abi::fmi2NewDiscreteStates;

/// fmi2Instantiate takes our own `fmi2CallbackFunctions` (the shipped library
/// uses no FFI crate), so its scalar arguments are checked here and the
/// struct's layout below.
const _: unsafe extern "C" fn(
    h::fmi2String,
    h::fmi2Type,
    h::fmi2String,
    h::fmi2String,
    *const types::fmi2CallbackFunctions,
    h::fmi2Boolean,
    h::fmi2Boolean,
) -> h::fmi2Component = abi::fmi2Instantiate;

const _: h::fmi2CallbackLogger = {
    let ours: Option<types::fmi2CallbackLogger> = None;
    ours
};

#[test]
fn callback_struct_has_the_header_layout() {
    type Ours = types::fmi2CallbackFunctions;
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
fn event_info_has_the_header_layout() {
    type Ours = types::fmi2EventInfo;
    type Theirs = h::fmi2EventInfo;
    assert_eq!(size_of::<Ours>(), size_of::<Theirs>());
    assert_eq!(align_of::<Ours>(), align_of::<Theirs>());
    macro_rules! same_offset {
        ($($field:ident),*) => {
            $(assert_eq!(
                offset_of!(Ours, $field),
                offset_of!(Theirs, $field),
                stringify!($field)
            );)*
        };
    }
    same_offset!(
        newDiscreteStatesNeeded,
        terminateSimulation,
        nominalsOfContinuousStatesChanged,
        valuesOfContinuousStatesChanged,
        nextEventTimeDefined,
        nextEventTime
    );
}

#[test]
fn enum_values_are_the_headers() {
    assert_eq!(types::fmi2CoSimulation, h::fmi2Type_fmi2CoSimulation);
    assert_eq!(types::fmi2ModelExchange, h::fmi2Type_fmi2ModelExchange);
}
