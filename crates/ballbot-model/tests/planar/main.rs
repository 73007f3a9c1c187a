//! Tests of the planar model and its controllers (crates/ballbot-model/src/model and control,
//! docs/MODEL.md, docs/CONTROL.md): one test binary, one module per property or controller; the
//! 3-D model has its own (tests/model3d).

mod control_double_loop;
mod control_estimator;
mod control_heading;
mod control_pd;
mod control_speed_loop;
mod control_state_feedback;
mod control_two_loop;
mod lqr;
mod model_energy;
mod model_kinematics;
mod model_linear;
mod model_physics;
mod paper_sims;
