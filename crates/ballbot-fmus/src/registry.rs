//! What fmu-build and the validation tests know about one FMU of the project: its declaration,
//! its cdylib package, a test experiment, and a way to simulate it directly in Rust (no FMI) to
//! compare the FMU's results against. The list of every FMU is [`every_fmu!`](crate::every_fmu).

use fmu_export::{Causality, FmuModel, ModelInfo};

/// An input signal of a test experiment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TestSignal {
    Const(f64),
    /// offset + amplitude * sin(2 pi freq_hz t)
    Sine {
        offset: f64,
        amplitude: f64,
        freq_hz: f64,
    },
    /// `before` until `time`, then `after`.
    Step {
        time: f64,
        before: f64,
        after: f64,
    },
}

impl TestSignal {
    pub fn at(&self, t: f64) -> f64 {
        match *self {
            TestSignal::Const(c) => c,
            TestSignal::Sine {
                offset,
                amplitude,
                freq_hz,
            } => offset + amplitude * (2.0 * std::f64::consts::PI * freq_hz * t).sin(),
            TestSignal::Step {
                time,
                before,
                after,
            } => {
                if t < time {
                    before
                } else {
                    after
                }
            }
        }
    }
}

/// The experiment the validation tests run on an FMU (through FMPy, the `fmi` crate and
/// directly in Rust).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TestSpec {
    pub stop_time: f64,
    /// Communication step (and output interval).
    pub step: f64,
    /// Start values set before initialization, by variable name.
    pub start_values: &'static [(&'static str, f64)],
    /// Input signals by variable name; other inputs keep their start value.
    pub inputs: &'static [(&'static str, TestSignal)],
    /// Allowed deviation of Model Exchange results (CVode, RK4) from the Rust reference, relative
    /// to max(1, the output's range).
    pub me_tolerance: f64,
    /// The same for FMPy's fixed-step explicit Euler (step / 10).
    pub euler_tolerance: f64,
    /// Outputs not compared in Model Exchange (e.g. counters of state events, whose instants
    /// depend on the integrator).
    pub me_skip: &'static [&'static str],
}

impl TestSpec {
    /// The FMU's default experiment, no start values, inputs at their start values.
    pub const fn default_for(info: &ModelInfo) -> TestSpec {
        TestSpec {
            stop_time: info.default_experiment.stop,
            step: info.default_experiment.step,
            start_values: &[],
            inputs: &[],
            me_tolerance: 1e-3,
            euler_tolerance: 3e-2,
            me_skip: &[],
        }
    }
}

/// Results: a time column and one column per output, one row per communication point.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    pub names: Vec<String>,
    pub time: Vec<f64>,
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.names.iter().position(|n| n == name)?;
        Some(self.rows.iter().map(|r| r[j]).collect())
    }

    /// CSV with a header `time,<names>` and full-precision numbers.
    pub fn to_csv(&self) -> String {
        let mut s = format!("time,{}\n", self.names.join(","));
        for (t, r) in self.time.iter().zip(&self.rows) {
            s.push_str(&format!("{t:?}"));
            for x in r {
                s.push_str(&format!(",{x:?}"));
            }
            s.push('\n');
        }
        s
    }
}

/// One FMU of the project.
#[derive(Clone, Copy)]
pub struct Fmu {
    pub info: &'static ModelInfo,
    /// The cdylib package under fmus/; its library file is lib<modelIdentifier>.so.
    pub package: &'static str,
    pub test: TestSpec,
    /// Simulate the test experiment directly in Rust (Co-Simulation steps, inputs held).
    pub reference: fn(&TestSpec) -> Result<Table, String>,
}

impl Fmu {
    /// The registry entry of model `M` built by cdylib package `package`.
    pub const fn of<M: FmuModel>(package: &'static str) -> Fmu {
        let info: &'static ModelInfo = const { &M::INFO };
        Fmu {
            info,
            package,
            test: TestSpec::default_for(info),
            reference: simulate_cs::<M>,
        }
    }

    pub const fn with_test(mut self, test: TestSpec) -> Fmu {
        self.test = test;
        self
    }
}

/// The Rust reference: exactly what a Co-Simulation master does (inputs sampled at the
/// communication points and held), but calling the model directly.
pub fn simulate_cs<M: FmuModel>(spec: &TestSpec) -> Result<Table, String> {
    let info = &M::INFO;
    let mut v: Vec<f64> = info.variables.iter().map(|x| x.start).collect();
    for (name, x) in spec.start_values {
        v[info.vr_of(name)?] = *x;
    }
    let inputs: Vec<(usize, TestSignal)> = spec
        .inputs
        .iter()
        .map(|(n, s)| Ok((info.vr_of(n)?, *s)))
        .collect::<Result<_, String>>()?;
    let t0 = info.default_experiment.start;
    let apply = |v: &mut Vec<f64>, t: f64| {
        for (i, s) in &inputs {
            v[*i] = s.at(t);
        }
    };
    apply(&mut v, t0);
    let mut model = M::initialize(&mut v, t0)?;
    let outs: Vec<usize> = (0..info.variables.len())
        .filter(|&i| info.variables[i].causality == Causality::Output)
        .collect();
    let mut table = Table {
        names: outs
            .iter()
            .map(|&i| info.variables[i].name.to_string())
            .collect(),
        time: vec![],
        rows: vec![],
    };
    let record = |table: &mut Table, v: &[f64], t: f64| {
        table.time.push(t);
        table.rows.push(outs.iter().map(|&i| v[i]).collect());
    };
    record(&mut table, &v, t0);
    let n = ((spec.stop_time - t0) / spec.step).round() as u64;
    for k in 0..n {
        let t = t0 + k as f64 * spec.step;
        apply(&mut v, t);
        model.do_step(&mut v, t, spec.step)?;
        // What an importer reads after the step: the instance evaluates outputs when read.
        let t1 = t0 + (k + 1) as f64 * spec.step;
        model.evaluate(&mut v, t1);
        record(&mut table, &v, t1);
    }
    Ok(table)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn signals() {
        assert_eq!(
            TestSignal::Step {
                time: 1.0,
                before: 0.0,
                after: 2.0
            }
            .at(0.999),
            0.0
        );
        assert_eq!(
            TestSignal::Step {
                time: 1.0,
                before: 0.0,
                after: 2.0
            }
            .at(1.0),
            2.0
        );
        let s = TestSignal::Sine {
            offset: 1.0,
            amplitude: 2.0,
            freq_hz: 0.25,
        };
        assert!((s.at(1.0) - 3.0).abs() < 1e-12);
    }
}
