// The control tables as data: every model of the servo-model table has one, items do not
// overlap, and the addresses the executor streams with are where the e-Manual puts them.
#include "executor/dynamixel/control_table.hpp"

#include <gtest/gtest.h>

namespace scara::executor {
namespace {

TEST(ControlTables, EveryModelHasAConsistentTable) {
  for (const robot::ServoModel& m : robot::servo_models()) {
    const auto table = control_table(m);
    ASSERT_FALSE(table.empty()) << m.name;
    const RegisterInfo* model = find_register(table, 0);
    ASSERT_TRUE(model) << m.name;
    EXPECT_EQ(model->factory_default, m.model_number) << m.name;
    for (std::size_t i = 1; i < table.size(); ++i)
      EXPECT_GE(table[i].address, table[i - 1].address + table[i - 1].size) << m.name << " " << table[i].name << " overlaps";
    for (const RegisterInfo& r : table) EXPECT_TRUE(r.size == 1 || r.size == 2 || r.size == 4) << r.name;
  }
}

TEST(ControlTables, Protocol2StreamingItems) {
  for (const char* name : {"XL430-W250", "XM430-W350", "MX-28(2.0)"}) {
    const auto table = control_table(*robot::find_servo_model(name));
    const RegisterInfo* velocity = find_register(table, reg2::kProfileVelocity);
    const RegisterInfo* goal = find_register(table, reg2::kGoalPosition);
    ASSERT_TRUE(velocity && goal) << name;
    EXPECT_EQ(velocity->address + velocity->size, goal->address) << "one SYNC_WRITE covers both";
    EXPECT_EQ(velocity->size + goal->size, reg2::kProfileAndGoalBytes);
    EXPECT_EQ(find_register(table, reg2::kPresentPosition)->size, reg2::kPositionBytes);
    EXPECT_EQ(find_register(table, reg2::kTorqueEnable)->address, 64);
    EXPECT_EQ(find_register(table, reg2::kOperatingMode)->factory_default, reg2::kPositionMode);
    EXPECT_FALSE(find_register(table, reg2::kPresentPosition)->writable);
  }
  EXPECT_EQ(find_register(control_table(*robot::find_servo_model("XM430-W350")), reg2::kVelocityLimit)->factory_default, 350);
}

TEST(ControlTables, Protocol2BaudRates) {
  const robot::ServoModel& xl = *robot::find_servo_model("XL430-W250");
  EXPECT_EQ(baud_rate_bps(1, xl), 57600);
  EXPECT_EQ(baud_rate_bps(3, xl), 1000000);
  EXPECT_EQ(baud_rate_bps(7, xl), 4500000);
  EXPECT_EQ(baud_rate_bps(8, xl), 0);
  EXPECT_EQ(baud_rate_bps(1, *robot::find_servo_model("MX-28")), 1000000) << "1.0: 2 000 000 / (1 + 1)";
}

}  // namespace
}  // namespace scara::executor
