#pragma once
// `robot rt-check`: runs robotd's loops on the wall clock (the simulated robot of a scenario, or a
// HIL robot file) beside a bare clock_nanosleep loop at the control loop's rate, priority and CPU,
// quiet and with a busy thread on every core, and reports how much later than the bare loop the
// control and base I/O loops wake (ratios of lateness percentiles measured in the same run).
// Exit 0 when measured (the targets' verdict is in the output), 2 on bad arguments or config.
namespace robot::app {

int rt_check_command(int argc, char** argv);

}  // namespace robot::app
