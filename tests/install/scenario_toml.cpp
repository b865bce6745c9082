// An outside user's program that reads a tms-fire scenario with tms::toml (toml++): a key overridden,
// the scenario written as TOML and read back; a value out of range refused with its key named. Prints
// one line; exits non-zero if the value does not come back or the bad value is not refused.
#include <cstdio>
#include <fstream>
#include <string>

#include <tms/io/scenario_toml.hpp>

int main() {
  tms::Scenario scenario;
  tms::apply_override(scenario, "furnace.hold_temperature=1523.15");
  const char* path = "tms_consumer_scenario.toml";  // in the working folder
  std::ofstream(path) << tms::scenario_to_toml(scenario);
  const tms::Scenario back = tms::read_scenario(path);

  std::string refusal;
  try {
    tms::apply_override(scenario, "furnace.hold_temperature=-1");
  } catch (const tms::ScenarioError& e) {
    refusal = e.what();
  }
  const bool named = refusal.find("hold_temperature") != std::string::npos;
  std::printf("tms scenario through toml++: furnace.hold_temperature = %.2f K read back from %s; -1 K %s\n",
              back.furnace.hold_temperature, path, named ? "refused with the key named" : "NOT refused");
  return back.furnace.hold_temperature == 1523.15 && named ? 0 : 1;
}
