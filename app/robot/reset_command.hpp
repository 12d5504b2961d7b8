#pragma once
// `robot reset`: the operator's reset of a running robotd (clears a latched e-stop or drive fault
// once its cause has gone), over the daemon's control socket. Exit 0 accepted, 1 refused (the
// cause persists: the answer says which), 2 no robotd answered.
namespace robot::app {

int reset_command(int argc, char** argv);

}  // namespace robot::app
