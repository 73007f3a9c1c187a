ballbot_fmu::export_fmu!(ballbot_fmu::fmus::plant::BallbotPlant);
