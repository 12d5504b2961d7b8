#include "app/recording/safety_inputs_message.hpp"

#include "app/recording/cdr.hpp"
#include "app/recording/ros_schema_text.hpp"

namespace robot::recording {

const RosSchema kSafetyInputsSchema{
    "robotd_msgs/msg/SafetyInputs",
    "# The safety inputs as the control loop read them; read_ok false: the read failed, which the loop\n"
    "# treats as a pressed e-stop and a switched-off enable.\n"
    "std_msgs/Header header\nuint32 sequence\nuint16 device_id\nbool read_ok\nbool estop_pressed\nbool enable_switch\n"
    "bool reset_button\n" ROBOT_HEADER_DEPS};

void encode_safety_inputs(std::vector<std::uint8_t>& out, const SafetyInputsReading& r) {
  CdrWriter w(out);
  w.stamp(r.stamp_ns);
  w.str("base_link");
  w.put<std::uint32_t>(r.inputs.sequence);
  w.put<std::uint16_t>(r.inputs.device_id);
  w.put<std::uint8_t>(r.read_ok ? 1 : 0);
  w.put<std::uint8_t>(r.inputs.estop_pressed ? 1 : 0);
  w.put<std::uint8_t>(r.inputs.enable_switch ? 1 : 0);
  w.put<std::uint8_t>(r.inputs.reset_button ? 1 : 0);
}

bool decode_safety_inputs(const std::uint8_t* data, std::size_t n, SafetyInputsReading& r) {
  CdrReader rd(data, n);
  std::string frame;
  std::uint8_t flags[4] = {2, 2, 2, 2};
  if (!rd.stamp(r.stamp_ns) || !rd.str(frame) || !rd.get(r.inputs.sequence) || !rd.get(r.inputs.device_id)) return false;
  for (std::uint8_t& f : flags) rd.get(f);
  if (!rd.ok() || rd.left() >= 4) return false;
  for (std::uint8_t f : flags)
    if (f > 1) return false;
  r.read_ok = flags[0] == 1;
  r.inputs.estop_pressed = flags[1] == 1;
  r.inputs.enable_switch = flags[2] == 1;
  r.inputs.reset_button = flags[3] == 1;
  r.inputs.timestamp_ns = r.stamp_ns;
  return true;
}

}  // namespace robot::recording
