// Metrics::Handle (grainlab/metrics.hpp): the scheduler's per-step metrics written through
// a claimed handle behave as writes through metrics["name"] do: the value lands in the
// map, a second writer of the name in the stage is an error naming both, and after a
// checkpoint's values replace the map (assign) or a new stage begins the handle finds its
// name again and is checked again.
#include <gtest/gtest.h>

#include <string>

#include "grainlab/errors.hpp"
#include "grainlab/metrics.hpp"

using namespace grainlab;

TEST(MetricsHandle, WritesLandInTheMapAsThroughTheName) {
  Metrics m;
  m.set_writer("scheduler");
  Metrics::Handle t = m["time"].claim(), e = m["wall_impulse_floor_z"].claim();
  t.set(2.5e-3);
  e.add(1.0);
  e.add(0.25);
  EXPECT_EQ(m.at("time"), 2.5e-3);
  EXPECT_EQ(m.at("wall_impulse_floor_z"), 1.25);  // a new name starts at 0, as metrics[k] += does
  m["time"] = 7.0;  // the same writer through the name: allowed
  t.add(1.0);
  EXPECT_EQ(m.at("time"), 8.0);
}

TEST(MetricsHandle, ASecondWriterOfAClaimedNameIsAnError) {
  Metrics m;
  m.set_writer("scheduler");
  Metrics::Handle k = m["kinetic_energy"].claim();
  k.set(1.0);
  m.set_writer("servo");
  try {
    m["kinetic_energy"] = 2.0;
    FAIL() << "a second writer was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'kinetic_energy' is written by both 'scheduler' and 'servo'"), std::string::npos) << what;
  }
}

TEST(MetricsHandle, FindsItsNameAgainAfterAssignAndIsCheckedAgainInANewStage) {
  Metrics m;
  m.set_writer("scheduler");
  Metrics::Handle s = m["step"].claim();
  s.set(10);
  m.assign({{"step", 40.0}, {"q", 1.0}});  // a checkpoint's values: the old node is gone
  s.add(1);
  EXPECT_EQ(m.at("step"), 41.0);
  EXPECT_EQ(m.at("q"), 1.0);

  m.new_stage();  // the writers are forgotten; another component takes the name first
  m.set_writer("sink");
  m["step"] = 3.0;
  m.set_writer("scheduler");
  EXPECT_THROW(s.set(4.0), InputError);  // the handle's writer is checked again
}
