//! A hand-written C RK4 step of the ballbot plant (`c/plant_rk4.c`), the anchor against which
//! benches/plant_step.rs measures the plant FMU's fmi2DoStep (BENCHMARKS.md). Not part of any FMU.

/// The C side's parameter block: the plant FMU's 20 parameters in declaration order, then the
/// constants `plant_c_prepare` derives from them.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct PlantC {
    pub params: [f64; 20],
    derived: [f64; 22],
}

extern "C" {
    fn plant_c_prepare(p: *mut PlantC);
    fn plant_c_rk4_step(p: *const PlantC, x: *mut f64, u: *const f64, h: f64);
}

impl PlantC {
    /// The C model for the 20 parameters in the plant FMU's order (alpha, beta, g, r_k, ...,
    /// coulomb_speed).
    pub fn new(params: [f64; 20]) -> PlantC {
        let mut p = PlantC {
            params,
            derived: [0.0; 22],
        };
        // SAFETY: `p` is a valid, exclusively borrowed PlantC whose layout matches the C struct
        // (20 + 9 + 9 + 4 doubles, repr(C)); the function only writes inside it.
        unsafe { plant_c_prepare(&mut p) };
        p
    }

    /// One classic RK4 step of size `h` from `x`, inputs `u` held.
    pub fn rk4_step(&self, x: &mut [f64; 10], u: &[f64; 9], h: f64) {
        // SAFETY: the pointers come from references to arrays of exactly the lengths the C
        // function reads (10 states, 9 inputs) and a prepared PlantC; nothing is retained.
        unsafe { plant_c_rk4_step(self, x.as_mut_ptr(), u.as_ptr(), h) };
    }
}
