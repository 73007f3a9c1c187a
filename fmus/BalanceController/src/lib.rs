ballbot_fmu::export_fmu!(ballbot_fmu::fmus::balance_controller::BalanceController);
