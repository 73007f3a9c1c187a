//! The three planar sub-models as seen by the estimator: which parameters each depends on and the
//! experiment columns it reads, into [`PlaneData`]. Their re-simulation is in
//! [`crate::plane_simulation`].
//!
//! A vertical plane (yz or xz) has the state [theta, omega, pos, vel] and the eq. 5 dynamics of
//! `model::dynamics::Plant::plane_accel`, driven by the virtual wheel torque G psi_ddot. The heading
//! plane has [theta_z, omega_z] and eq. 7, theta_z'' = Q_z G_z psi_ddot_z. The input of every plane is
//! its virtual wheel acceleration psi_ddot_v = J psi_ddot_r (eq. 8) from the omni-wheel
//! accelerations the plant received, as the record's [`InputModel`] reconstructs them: one value
//! per sample interval (row k's input acts on [t_k, t_k+1)) or several, each held over its part of
//! the interval (the speed loops' 1 kHz output).
//!
//! The measured outputs are theta and omega (IMU) and the virtual wheel angle psi_v = J psi_r from
//! the encoders, which the no-slip kinematics tie to the state: psi_x = (y_k - r_k theta_x) / r_w,
//! psi_y = (x_k - r_k theta_y) / r_w, psi_z = (r_k / r_w) theta_z. The encoder speeds are not fitted:
//! they carry the same information as psi, and differenced encoder counts would add a half-sample lag.

use crate::input::InputModel;
use crate::param::Param;
use crate::plane_simulation::InputSteps;
use crate::IdentError;
use ballbot_model::model::kinematics::wheel_jacobian;
use ballbot_model::model::Params;
use ballbot_record::Recording;

/// One of the three planar sub-models.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PlaneModel {
    /// q = [y_k, theta_x], input psi_ddot_x, gain G_x.
    Yz,
    /// q = [x_k, theta_y], input psi_ddot_y, gain G_y.
    Xz,
    /// theta_z, input psi_ddot_z, gain Q_z G_z.
    Heading,
}

/// Names of the fitted output channels per plane: [theta, omega, psi].
pub const CHANNELS: usize = 3;

impl PlaneModel {
    pub const ALL: [PlaneModel; 3] = [PlaneModel::Yz, PlaneModel::Xz, PlaneModel::Heading];

    pub fn name(self) -> &'static str {
        match self {
            PlaneModel::Yz => "yz",
            PlaneModel::Xz => "xz",
            PlaneModel::Heading => "xy",
        }
    }

    pub fn parse(s: &str) -> Result<PlaneModel, IdentError> {
        match s.trim().to_ascii_lowercase().as_str() {
            "yz" => Ok(PlaneModel::Yz),
            "xz" => Ok(PlaneModel::Xz),
            "xy" | "heading" => Ok(PlaneModel::Heading),
            _ => Err(IdentError::Options(format!(
                "unknown plane {s:?}; expected yz, xz or xy (heading)"
            ))),
        }
    }

    /// Index of the plane's component in psi_v = [psi_x, psi_y, psi_z].
    pub fn virtual_index(self) -> usize {
        match self {
            PlaneModel::Yz => 0,
            PlaneModel::Xz => 1,
            PlaneModel::Heading => 2,
        }
    }

    /// Number of states of the planar model.
    pub fn n_states(self) -> usize {
        match self {
            PlaneModel::Heading => 2,
            _ => 4,
        }
    }

    /// The input gain parameter of the plane.
    pub fn gain(self) -> Param {
        match self {
            PlaneModel::Yz => Param::Gx,
            PlaneModel::Xz => Param::Gy,
            PlaneModel::Heading => Param::Gz,
        }
    }

    /// Whether the plane's response depends on `q`.
    pub fn depends_on(self, q: Param) -> bool {
        match self {
            PlaneModel::Heading => matches!(q, Param::Gz | Param::Qz),
            _ => {
                matches!(q, Param::Jk | Param::Jb | Param::Jw | Param::Bvk | Param::L)
                    || q == self.gain()
            }
        }
    }

    /// Output channel names: the FMU variable of the tilt/heading, its rate, and the virtual wheel.
    pub fn channel_names(self) -> [&'static str; CHANNELS] {
        match self {
            PlaneModel::Yz => ["theta_x", "omega_x", "psi_x"],
            PlaneModel::Xz => ["theta_y", "omega_y", "psi_y"],
            PlaneModel::Heading => ["theta_z", "omega_z", "psi_z"],
        }
    }

    pub fn channel_units(self) -> [&'static str; CHANNELS] {
        ["rad", "rad/s", "rad"]
    }
}

/// The recorded data of one planar experiment: input and the three measured outputs.
#[derive(Clone, Debug, PartialEq)]
pub struct PlaneData {
    pub plane: PlaneModel,
    /// Sample period [s].
    pub dt: f64,
    /// Time of sample 0 [s].
    pub t0: f64,
    /// Virtual wheel acceleration [rad/s2]: `steps` values per sample interval, value j of
    /// sample k held over [t_k + j dt/steps, t_k + (j+1) dt/steps).
    pub u: Vec<f64>,
    /// Input steps per sample interval (1: held over the sample).
    pub steps: usize,
    /// Measured [theta, omega, psi_v] per sample.
    pub y: [Vec<f64>; CHANNELS],
}

impl PlaneData {
    /// Extracts the plane's input and outputs from an experiment recording with the FMUs' column
    /// names (`theta_*`, `omega_*`, `psi_1..3`, and the input columns `input` reads); `known`
    /// supplies alpha and beta for J.
    pub fn from_recording(
        rec: &Recording,
        plane: PlaneModel,
        known: &Params,
        input: &InputModel,
    ) -> Result<Self, IdentError> {
        let time = rec.time();
        let dt = uniform_step(&time)?;
        let j = wheel_jacobian(known.alpha, known.beta);
        if j.iter().any(|v| !v.is_finite()) {
            return Err(IdentError::Record(format!(
                "wheel geometry alpha = {}, beta = {} gives a singular J",
                known.alpha, known.beta
            )));
        }
        let i = plane.virtual_index();
        let virt = |prefix: &str| -> Result<Vec<f64>, IdentError> {
            let c: Vec<Vec<f64>> = (1..=3)
                .map(|w| rec.column(&format!("{prefix}_{w}")))
                .collect::<Result<_, _>>()?;
            Ok((0..time.len())
                .map(|k| j[(i, 0)] * c[0][k] + j[(i, 1)] * c[1][k] + j[(i, 2)] * c[2][k])
                .collect())
        };
        let steps = input.steps_per_sample(dt)?;
        let wheels = input.wheel_accelerations(rec, dt)?;
        let u = (0..wheels[0].len())
            .map(|k| j[(i, 0)] * wheels[0][k] + j[(i, 1)] * wheels[1][k] + j[(i, 2)] * wheels[2][k])
            .collect();
        let psi = virt("psi")?;
        let names = plane.channel_names();
        let theta = rec.column(names[0])?;
        let omega = rec.column(names[1])?;
        let data = PlaneData {
            plane,
            dt,
            t0: time[0],
            u,
            steps,
            y: [theta, omega, psi],
        };
        data.check()?;
        Ok(data)
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.y[0].len()
    }

    pub fn is_empty(&self) -> bool {
        self.y[0].is_empty()
    }

    /// The input steps of sample `k`.
    pub fn input(&self, k: usize) -> &[f64] {
        &self.u[k * self.steps..(k + 1) * self.steps]
    }

    /// The input steps of samples `start..start + len`.
    pub fn inputs(&self, start: usize, len: usize) -> InputSteps<'_> {
        InputSteps {
            u: &self.u[start * self.steps..(start + len) * self.steps],
            steps: self.steps,
            dt: self.dt,
        }
    }

    /// Rejects non-finite or absurdly large samples and mismatched lengths, naming the channel and row.
    pub fn check(&self) -> Result<(), IdentError> {
        let n = self.len();
        if self.steps == 0 || self.u.len() != n * self.steps {
            return Err(IdentError::Record(format!(
                "{}-plane data: {} input values for {n} samples at {} steps per sample",
                self.plane.name(),
                self.u.len(),
                self.steps
            )));
        }
        if n < 10 {
            return Err(IdentError::Record(format!(
                "{}-plane data: {n} samples, need at least 10",
                self.plane.name()
            )));
        }
        let names = self.plane.channel_names();
        for (c, y) in self.y.iter().enumerate() {
            if y.len() != n {
                return Err(IdentError::Record(format!(
                    "{}-plane data: channel {} has {} samples, the tilt {n}",
                    self.plane.name(),
                    names[c],
                    y.len()
                )));
            }
        }
        let all = std::iter::once(("input", &self.u)).chain(names.iter().copied().zip(&self.y));
        // Beyond any angle, rate or acceleration a ballbot record holds (and where the model's
        // squares overflow): a unit or parsing error, not a measurement.
        const PLAUSIBLE: f64 = 1e9;
        for (name, v) in all {
            if let Some(i) = v.iter().position(|x| !x.is_finite() || x.abs() > PLAUSIBLE) {
                let x = v[i];
                let (k, step) = if name == "input" {
                    (i / self.steps, format!(" (input step {})", i % self.steps))
                } else {
                    (i, String::new())
                };
                return Err(IdentError::Record(format!(
                    "{}-plane data: {name} = {x:e} at sample {k}{step} is not a plausible value \
                     (finite, within +-{PLAUSIBLE:e})",
                    self.plane.name(),
                )));
            }
        }
        Ok(())
    }
}

/// The sample period of a time grid, checked to be uniform to 1e-6 relative (two rows at least).
pub fn uniform_step(t: &[f64]) -> Result<f64, IdentError> {
    if t.len() < 2 {
        return Err(IdentError::Record(format!(
            "recording has {} rows, need at least 2",
            t.len()
        )));
    }
    let dt = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    if !(dt > 0.0 && dt.is_finite()) {
        return Err(IdentError::Record(
            "recording: time does not increase".into(),
        ));
    }
    for (k, w) in t.windows(2).enumerate() {
        if ((w[1] - w[0]) - dt).abs() > 1e-6 * dt {
            return Err(IdentError::Record(format!(
                "recording: time step {} s at row {} differs from the mean step {dt} s; \
                 resample to a uniform grid first",
                w[1] - w[0],
                k + 1
            )));
        }
    }
    Ok(dt)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_parse_back() {
        for pl in PlaneModel::ALL {
            assert_eq!(PlaneModel::parse(pl.name()).unwrap(), pl);
        }
        assert!(matches!(
            PlaneModel::parse("zz"),
            Err(IdentError::Options(_))
        ));
    }

    #[test]
    fn unusable_records_are_record_errors() {
        let mut rec = Recording::new(vec!["theta_x".into()]);
        for k in 0..20 {
            rec.push(vec![k as f64 * 0.008, 0.0]);
        }
        let e =
            PlaneData::from_recording(&rec, PlaneModel::Yz, &Params::default(), &InputModel::Held)
                .unwrap_err();
        assert!(matches!(e, IdentError::Record(_)), "{e:?}");
        assert!(e.to_string().contains("psi_"), "{e}");
        let e = uniform_step(&[0.0, 0.008, 0.024]).unwrap_err();
        assert!(matches!(e, IdentError::Record(_)), "{e:?}");
        assert!(e.to_string().contains("at row 1"), "{e}");
    }

    #[test]
    fn dependencies() {
        assert!(PlaneModel::Yz.depends_on(Param::Gx) && !PlaneModel::Yz.depends_on(Param::Gy));
        assert!(PlaneModel::Xz.depends_on(Param::L) && !PlaneModel::Xz.depends_on(Param::Gz));
        assert!(
            PlaneModel::Heading.depends_on(Param::Qz) && !PlaneModel::Heading.depends_on(Param::Jw)
        );
    }
}
