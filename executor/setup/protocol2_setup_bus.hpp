#pragma once
// `scara-exec setup` on a Protocol 2.0 bus (XL430-W250, XM430-W350, MX-28 2.0): one broadcast
// PING per rate finds every servo, the mode is the Operating Mode register (4 Extended Position
// for a multi-turn joint, 3 Position otherwise) and the limits are the Min/Max Position Limit.
#include <optional>

#include "executor/dynamixel/bus.hpp"
#include "executor/setup/setup_bus.hpp"

namespace scara::executor {

class Protocol2SetupBus final : public SetupBus {
 public:
  //! turnaround_us: USB and OS allowance per reply, as for scara-exec. broadcast_slot_us:
  //! the broadcast PING's wait per possible ID beyond its status's wire time; nothing: kBroadcastSlotUs.
  Protocol2SetupBus(SerialPort& port, int turnaround_us, std::optional<int> broadcast_slot_us = std::nullopt)
      : port_(port), turnaround_us_(turnaround_us), broadcast_slot_us_(broadcast_slot_us) {}
  std::string_view protocol() const override { return "Protocol 2.0"; }
  std::vector<int> baud_rates() const override;
  std::optional<std::string> use_baud(int bps) override;
  Expected<std::vector<PingHit>, std::string> discover(std::span<const std::uint8_t> ids) override;
  std::string_view discovery_method() const override;
  Expected<FoundServo, std::string> read_servo(std::uint8_t id) override;
  std::optional<std::string> write(std::uint8_t id, Setting setting, std::int32_t value,
                                   const robot::ServoModel& model) override;
  Expected<std::vector<SettingValue>, std::string> targets(const robot::JointDescription& joint,
                                                           int bus_bps) const override;
  int baud_bps(std::int32_t baud_raw, const robot::ServoModel& model) const override;
  std::string describe_mode(const FoundServo& servo) const override;
  std::string describe_value(Setting setting, std::int32_t value, const robot::ServoModel& model) const override;

  //! DynamixelSDK's broadcast PING slot per possible ID (docs/dynamixel.md).
  static constexpr int kBroadcastSlotUs = 3000;
  //! How long the statuses to one broadcast PING may take at bps: the wire time of a PING status
  //! and slot_us per possible ID, and 16 ms; with kBroadcastSlotUs, DynamixelSDK's allowance.
  static double broadcast_window_us(int bps, int slot_us = kBroadcastSlotUs);

 private:
  //! The IDs whose status to one broadcast PING came, and those whose status came damaged.
  std::optional<std::vector<PingHit>> broadcast_ping();
  SerialPort& port_;
  int turnaround_us_;
  std::optional<int> broadcast_slot_us_;
  int bps_ = 0;
  std::optional<Bus> bus_;  //!< at bps_; set by use_baud(), which comes first
};

}  // namespace scara::executor
