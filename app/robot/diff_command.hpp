#pragma once
// `robot diff A.mcap B.mcap [--channel TOPIC] [--plot OUT.png] [--json]`: two recordings compared
// channel by channel (a live run and its replay, or the same drive before and after a change to an
// estimator). Exit 0 identical, 1 different, 2 bad arguments or a bad file.
namespace robot::app {

int diff_command(int argc, char** argv);

}  // namespace robot::app
