//! FMU states: fmi2GetFMUstate/SetFMUstate/FreeFMUstate and their byte format.
//!
//! Byte format, version 3 (all integers little-endian; the model's evolving part is an `Option`,
//! none before initialization):
//!
//! | bytes | content |
//! |---|---|
//! | 8 | magic `RSFMI2ST` |
//! | 2 | format version (2) |
//! | 2 | GUID length g |
//! | g | GUID of the FMU (UTF-8) |
//! | 8 | payload length p |
//! | p | payload: postcard encoding of the instance's [`InstanceData`] (state machine, time, values, the model's [`FmuModel::Evolving`]) |
//! | 4 | CRC-32 (IEEE) of all bytes before it |

use super::access::{check_kind, check_value, effective_initial};
use super::instance::{Instance, InstanceData};
use super::state::State;
use super::status::{error, FmiResult};
use crate::model::{Causality, FmuModel, Initial};

pub const MAGIC: &[u8; 8] = b"RSFMI2ST";
/// 3: the model's evolving part only (2 held the whole model).
pub const FORMAT_VERSION: u16 = 3;

/// What an `fmi2FMUstate` points to: the instance's data with the model's evolving part only.
/// The tag (from the GUID) lets fmi2SetFMUstate reject a pointer that another FMU handed out.
#[repr(C)]
pub struct StateBox<M: FmuModel> {
    pub tag: u64,
    pub data: InstanceData<M::Evolving>,
}

/// The tag of an FMU's states: the first 8 bytes of a CRC-based digest of the GUID.
pub fn tag_of(guid: &str) -> u64 {
    let a = crc32fast::hash(guid.as_bytes()) as u64;
    let b = crc32fast::hash(&[guid.as_bytes(), b"#state"].concat()) as u64;
    (a << 32) | b | 1
}

impl<M: FmuModel> Instance<M> {
    pub fn state_tag(&self) -> u64 {
        tag_of(&self.guid)
    }

    /// A copy of the current state: what evolves, not what the parameters give.
    pub fn snapshot(&self) -> StateBox<M> {
        let model = self.data.model.as_ref().map(M::evolving);
        StateBox {
            tag: self.state_tag(),
            data: self.data.with_model(model),
        }
    }

    /// Restore a state taken from an instance of this FMU: the model is rebuilt from the
    /// state's parameter values and continues from its evolving part.
    pub fn restore(&mut self, s: &StateBox<M>) -> FmiResult {
        self.data = self.restored(&s.data)?;
        self.preview = None;
        self.log_event(&format!("FMU state restored at t = {}", self.data.time));
        Ok(())
    }

    /// The instance data `data` stands for, after every check a value set through the API
    /// passes, with the model rebuilt ([`FmuModel::restore`]).
    fn restored(&self, data: &InstanceData<M::Evolving>) -> FmiResult<InstanceData<M>> {
        if !data.state.belongs_to(self.co_simulation)
            // StartAndEnd and Fatal are no states to continue from; this layer never enters the
            // three step states (steps are synchronous and a failed step is an error).
            || matches!(
                data.state,
                State::StartAndEnd
                    | State::Fatal
                    | State::StepInProgress
                    | State::StepFailed
                    | State::StepCanceled
            )
        {
            let kind = if self.co_simulation {
                "Co-Simulation"
            } else {
                "Model Exchange"
            };
            return Err(error(format!(
                "the FMU state is in state {}, which a {kind} instance cannot take",
                (self.version.state_name)(data.state)
            )));
        }
        if data.values.len() != M::INFO.variables.len() {
            return Err(error(format!(
                "the FMU state holds {} values, {} has {} variables",
                data.values.len(),
                M::INFO.name,
                M::INFO.variables.len()
            )));
        }
        // A state may come from bytes anyone could have written: it must pass every check that
        // values set through the API pass, or restoring it could make later calls misbehave.
        let bad = |what: String| Err(error(format!("the FMU state is invalid: {what}")));
        let times = [
            ("time", Some(data.time)),
            ("startTime", Some(data.start_time)),
            ("stopTime", data.stop_time),
            ("tolerance", data.tolerance),
            ("last step size", data.last_step),
            ("next time event", data.next_event),
            ("last successful time", Some(data.last_successful_time)),
        ];
        for (name, t) in times {
            if let Some(t) = t.filter(|t| !t.is_finite()) {
                return bad(format!("{name} is {t}"));
            }
        }
        if data.tolerance.is_some_and(|t| t <= 0.0) || data.last_step.is_some_and(|h| h <= 0.0) {
            return bad("tolerance and step size must be > 0".into());
        }
        if data
            .stop_time
            .is_some_and(|t1| t1 < data.start_time || t1 < data.time)
        {
            return bad(format!(
                "time {} or startTime {} is after stopTime {}",
                data.time,
                data.start_time,
                data.stop_time.unwrap_or(0.0)
            ));
        }
        if data.time < data.start_time {
            return bad(format!(
                "time {} is before startTime {}",
                data.time, data.start_time
            ));
        }
        for (v, &x) in M::INFO.variables.iter().zip(&data.values) {
            // Parameters, inputs and start values (initial exact or approx) as fmi2Set* checks
            // them; everything else by kind only.
            let settable = matches!(v.causality, Causality::Parameter | Causality::Input)
                || matches!(effective_initial(v), Some(Initial::Exact | Initial::Approx));
            let checked = if settable {
                check_value(v, x, self.version)
            } else {
                check_kind(v, x, self.version)
            };
            if let Err(why) = checked {
                return bad(format!("\"{}\" = {x} {why}", v.name));
            }
        }
        if let Some((path, x)) = super::finite::non_finite_in(&data.model) {
            return bad(format!("the model's internal {path} is {x}"));
        }
        // The model exists exactly from fmi2ExitInitializationMode on; a state in Error may come
        // from either side (a refused initialization leaves no model).
        let before_init = matches!(data.state, State::Instantiated | State::InitializationMode);
        let state = (self.version.state_name)(data.state);
        match (&data.model, before_init, data.state) {
            (Some(_), true, _) => bad(format!(
                "in state {state} it holds a model, which exists only after initialization"
            )),
            (None, false, s) if s != State::Error => {
                bad(format!("in state {state} it holds no model"))
            }
            (Some(evolving), false, _) => {
                let model = M::restore(&data.values, data.time, evolving.clone())
                    .map_err(|e| error(format!("the FMU state is invalid: {e}")))?;
                Ok(data.with_model(Some(model)))
            }
            _ => Ok(data.with_model(None)),
        }
    }

    /// Encode a state in the byte format above.
    pub fn serialize_state(&self, s: &StateBox<M>) -> FmiResult<Vec<u8>> {
        let payload = postcard::to_allocvec(&s.data)
            .map_err(|e| error(format!("cannot encode the FMU state: {e}")))?;
        let g = self.guid.as_bytes();
        let mut out = Vec::with_capacity(24 + g.len() + payload.len());
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        out.extend_from_slice(&(g.len() as u16).to_le_bytes());
        out.extend_from_slice(g);
        out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
        out.extend_from_slice(&payload);
        let crc = crc32fast::hash(&out);
        out.extend_from_slice(&crc.to_le_bytes());
        Ok(out)
    }

    /// Decode bytes from [`Instance::serialize_state`]; every way they can be wrong is an error.
    pub fn deserialize_state(&self, bytes: &[u8]) -> FmiResult<StateBox<M>> {
        let n = bytes.len();
        let short = || error(format!("serialized FMU state too short ({n} bytes)"));
        if n < 12 {
            return Err(short());
        }
        if &bytes[..8] != MAGIC {
            return Err(error(
                "the bytes are not a serialized FMU state of this FMI layer (bad magic)",
            ));
        }
        let version = u16::from_le_bytes([bytes[8], bytes[9]]);
        if version != FORMAT_VERSION {
            return Err(error(format!(
                "serialized FMU state has format version {version}, this FMU reads version {FORMAT_VERSION}"
            )));
        }
        let g = u16::from_le_bytes([bytes[10], bytes[11]]) as usize;
        let head = 12 + g + 8;
        if n < head + 4 {
            return Err(short());
        }
        let p = u64::from_le_bytes(bytes[12 + g..head].try_into().map_err(|_| short())?);
        let total = (head as u64).checked_add(p).and_then(|x| x.checked_add(4));
        if total != Some(n as u64) {
            return Err(error(format!(
                "serialized FMU state has the wrong size: {n} bytes given, the header says {}",
                total.map_or("more than 2^64".to_string(), |t| t.to_string())
            )));
        }
        let body = n - 4;
        let crc = u32::from_le_bytes(bytes[body..].try_into().map_err(|_| short())?);
        if crc32fast::hash(&bytes[..body]) != crc {
            return Err(error(
                "serialized FMU state is corrupted (checksum mismatch)",
            ));
        }
        let guid = String::from_utf8_lossy(&bytes[12..12 + g]);
        if guid != self.guid {
            return Err(error(format!(
                "serialized FMU state belongs to another FMU (GUID {guid}, this is {} with GUID {})",
                M::INFO.name,
                self.guid
            )));
        }
        let data: InstanceData<M::Evolving> = postcard::from_bytes(&bytes[head..body])
            .map_err(|e| error(format!("serialized FMU state cannot be decoded: {e}")))?;
        // Refused here already, not only when it is set.
        self.restored(&data)?;
        Ok(StateBox {
            tag: self.state_tag(),
            data,
        })
    }
}
