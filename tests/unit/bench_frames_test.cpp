// The bench's --frames: a picture per executed step, drawn as /v1/render draws a plan (the step
// over the footprints it was planned against), with where physics left the objects after it and
// the step's disagreements as notes.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "pushmog/bench/bench_run.hpp"
#include "pushmog/bench/closed_loop.hpp"
#include "pushmog/bench/disagreement.hpp"
#include "pushmog/bench/svg_frames.hpp"
#include "scene_builders.hpp"

namespace {

using namespace pushmog;
using pushmog::testing::scene_of;
using pushmog::testing::square;

std::filesystem::path fresh_directory(const std::string& name) {
  const std::filesystem::path directory = std::filesystem::path(::testing::TempDir()) /
                                          ("pushmog-frames-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(directory);
  return directory;
}

std::string read(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> files_in(const std::filesystem::path& directory) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(directory)) names.push_back(entry.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

int occurrences(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

const drawing::Group* group_of(const drawing::Figure& figure, const std::string& role) {
  for (const drawing::Group& group : figure.groups) {
    if (group.role == role) return &group;
  }
  return nullptr;
}

std::string data_of(const drawing::Group& group, const std::string& name) {
  for (const drawing::Attribute& a : group.data) {
    if (a.name == name) return a.value;
  }
  return {};
}

int objects_on_table(const sim::SimWorld& world) {
  int n = 0;
  for (std::size_t i = 0; i < world.object_count(); ++i) n += world.on_table(i) ? 1 : 0;
  return n;
}

bench::EpisodeOptions episode_for(planner::Policy policy) {
  bench::EpisodeOptions options;
  options.plan.policy = policy;
  return options;
}

// Two squares 3 cm apart: push-mog pushes one against the other, then lifts both.
planner::Scene pushable_pair() {
  return scene_of({square("a", {0.2, 0.2}, 0.03), square("b", {0.26, 0.21}, 0.03)});
}

bench::EpisodeResult run_with_frames(const planner::Scene& scene, const bench::EpisodeOptions& options,
                                     const std::filesystem::path& directory) {
  bench::FrameWriter frames(directory, options.plan.policy, 3, options.plan.gripper);
  return bench::run_episode(scene, options, [&](const bench::StepView& view) { frames.write(view); });
}

TEST(BenchFrames, OneSvgPerStepIsThePlanDrawingOfThatStepWithTheWorldAfterIt) {
  const std::filesystem::path directory = fresh_directory("push-grasp");
  const bench::EpisodeResult r = run_with_frames(pushable_pair(), episode_for(planner::Policy::push_mog), directory);
  ASSERT_EQ(r.end, bench::EpisodeEnd::cleared);
  ASSERT_GE(r.pushes, 1);

  std::vector<std::string> expected_names;
  for (std::size_t k = 0; k < r.steps.size(); ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "push-mog-scene3-step%03zu.svg", k + 1);
    expected_names.emplace_back(name);
  }
  ASSERT_EQ(files_in(directory), expected_names);

  for (std::size_t k = 0; k < r.steps.size(); ++k) {
    SCOPED_TRACE(expected_names[k]);
    const std::string svg = read(directory / expected_names[k]);
    EXPECT_EQ(svg.rfind("<svg ", 0), 0u);
    EXPECT_NE(svg.find("class=\"pushmog-plan\""), std::string::npos);
    EXPECT_EQ(occurrences(svg, "<g class=\"world\""), 1);
    EXPECT_NE(svg.find("data-steps=\"1\""), std::string::npos);  // the executed step alone
    const bench::StepRecord& record = r.steps[k];
    if (const auto* push = std::get_if<sim::PushReport>(&record.outcome)) {
      EXPECT_EQ(occurrences(svg, "<g class=\"step push\""), 1);
      EXPECT_EQ(occurrences(svg, "<g class=\"step grasp\""), 0);
      EXPECT_NE(svg.find("data-object=\"" + r.object_ids.at(push->object) + "\""), std::string::npos);
      EXPECT_NE(svg.find("class=\"push-path\""), std::string::npos);
    } else {
      const auto& grasp = std::get<planner::GraspStep>(record.step);
      EXPECT_EQ(occurrences(svg, "<g class=\"step grasp\""), 1);
      EXPECT_EQ(occurrences(svg, "<g class=\"step push\""), 0);
      EXPECT_NE(svg.find("data-expected=\"" + std::to_string(grasp.expected_count) + "\""), std::string::npos);
      EXPECT_NE(svg.find("class=\"expected-count\""), std::string::npos);
    }
    const std::vector<std::string> found = bench::disagreements(record, r.object_ids);
    EXPECT_EQ(occurrences(svg, "class=\"note\""), 2 + static_cast<int>(found.size()));
    for (const std::string& d : found) EXPECT_NE(svg.find(d), std::string::npos) << d;
  }
  // The push leaves both objects on the table; the grasp takes both away.
  EXPECT_EQ(occurrences(read(directory / expected_names.front()), "class=\"world-outline\""), 2);
  EXPECT_EQ(occurrences(read(directory / expected_names.back()), "class=\"world-outline\""), 0);
}

TEST(BenchFrames, TheStepIsDrawnOverTheFootprintsItWasPlannedAgainstWithItsCluster) {
  int frames = 0;
  const auto check = [&](const bench::StepView& view) {
    ++frames;
    const drawing::Figure figure = bench::frame_figure(view, planner::Policy::push_mog, 0, view.world.gripper());
    EXPECT_EQ(figure.role, "pushmog-plan");
    std::size_t k = 0;
    for (const drawing::Group& group : figure.groups) {
      if (group.role != "object") continue;
      ASSERT_LT(k, view.predicted.size());
      EXPECT_EQ(data_of(group, "object"), view.observation.scene.objects[k].id);
      const auto& outline = std::get<drawing::Polygon>(group.shapes.front());
      EXPECT_EQ(outline.points, view.predicted[k].vertices());
      ++k;
    }
    EXPECT_EQ(k, view.predicted.size());
    const int cluster = std::visit([](const auto& step) { return step.cluster; }, view.record.step);
    const auto planned = std::find_if(view.plan.clusters.begin(), view.plan.clusters.end(),
                                      [&](const planner::Cluster& c) { return c.id == cluster; });
    ASSERT_NE(planned, view.plan.clusters.end());
    int members = 0;
    for (const drawing::Group& group : figure.groups) members += data_of(group, "cluster") == "0" && group.role == "object";
    EXPECT_EQ(members, static_cast<int>(planned->objects.size()));
    // The world is drawn last, on top, one outline per object still on the table.
    ASSERT_FALSE(figure.groups.empty());
    EXPECT_EQ(figure.groups.back().role, "world");
    const drawing::Group* world = group_of(figure, "world");
    ASSERT_NE(world, nullptr);
    const auto outlines = std::count_if(world->shapes.begin(), world->shapes.end(), [](const drawing::Shape& s) {
      return std::holds_alternative<drawing::Polygon>(s);
    });
    EXPECT_EQ(outlines, objects_on_table(view.world));
    for (const drawing::Shape& shape : world->shapes) {
      if (const auto* p = std::get_if<drawing::Polygon>(&shape)) {
        EXPECT_FALSE(p->paint.fill.has_value());
        for (const planner::Vec2 v : p->points) {
          EXPECT_GE(v.x, figure.view.min.x);
          EXPECT_LE(v.x, figure.view.max.x);
          EXPECT_GE(v.y, figure.view.min.y);
          EXPECT_LE(v.y, figure.view.max.y);
        }
      }
    }
  };
  const bench::EpisodeResult r = bench::run_episode(pushable_pair(), episode_for(planner::Policy::push_mog), check);
  EXPECT_EQ(frames, static_cast<int>(r.steps.size()));
  EXPECT_GE(frames, 2);
}

// 10 cm across, wider than the stroke: every grasp leaves it behind, which the frame says.
TEST(BenchFrames, AFailedGraspsFrameCarriesItsDisagreementAsANote) {
  const std::filesystem::path directory = fresh_directory("failed");
  bench::EpisodeOptions options = episode_for(planner::Policy::sog);
  options.max_trips = 1;
  const bench::EpisodeResult r = run_with_frames(scene_of({square("wide", {0.3, 0.2}, 0.1)}), options, directory);
  ASSERT_EQ(r.failed_trips, 1);
  ASSERT_EQ(files_in(directory), std::vector<std::string>{"sog-scene3-step001.svg"});
  const std::string svg = read(directory / "sog-scene3-step001.svg");
  EXPECT_NE(svg.find("<g class=\"step grasp\""), std::string::npos);
  EXPECT_NE(svg.find("data-feasible=\"false\""), std::string::npos);
  EXPECT_EQ(occurrences(svg, "class=\"note\""), 3);
  EXPECT_NE(svg.find("left behind: wide"), std::string::npos);
  EXPECT_EQ(occurrences(svg, "class=\"world-outline\""), 1);
  EXPECT_NE(svg.find("sog scene 3, trip 1, plan step 0: grasp lifted 0 of 0 expected"), std::string::npos);
}

TEST(BenchFrames, TheBenchWritesPngFramesWhenAsked) {
  const std::filesystem::path directory = fresh_directory("png");
  bench::BenchConfig config;
  config.policies = {planner::Policy::push_mog};
  config.given_scenes = {pushable_pair()};
  config.scenes = 1;
  config.frames = directory;
  config.frame_format = bench::FrameFormat::png;
  const std::vector<bench::PolicyRun> runs = bench::run_bench(config);
  ASSERT_EQ(runs.size(), 1u);
  const bench::EpisodeResult& episode = runs.front().scenes.front().episode;
  const std::vector<std::string> names = files_in(directory);
  ASSERT_EQ(names.size(), episode.steps.size());
  for (const std::string& name : names) {
    EXPECT_EQ(name.rfind("push-mog-scene0-step", 0), 0u) << name;
    EXPECT_EQ(std::filesystem::path(name).extension(), ".png");
    EXPECT_EQ(read(directory / name).rfind("\x89PNG\r\n\x1a\n", 0), 0u) << name;
  }
}

TEST(BenchFrames, AnUnwritableDirectoryIsAFrameError) {
  const std::filesystem::path file = fresh_directory("not-a-directory");
  std::ofstream(file) << "a file";
  EXPECT_THROW(bench::FrameWriter(file / "frames", planner::Policy::sog, 0, planner::Gripper{}), bench::FrameError);
  std::filesystem::remove(file);
}

}  // namespace
