ballbot_fmu::export_fmu!(ballbot_fmu::fmus::speed_loops::SpeedLoops);
