#pragma once
// `robot hil-twins`: CiA 402 drive twins in a process of their own, as real drives are, serving a
// CAN bus over a UNIX seqpacket socket (one struct can_frame per record). robotd connects with
// `canopen.interface: unix:PATH`. The twins move their own motors, stop them by themselves when
// robotd falls silent (their heartbeat consumer and RPDO deadline), keep their state when robotd
// dies and take the next connection, and log every motor's velocity with monotonic timestamps.
namespace robot::app {

int hil_twins_command(int argc, char** argv);

}  // namespace robot::app
