#include "pushmog/planner/policy.hpp"

#include <algorithm>
#include <array>
#include <numeric>

#include "pushmog/planner/clustering.hpp"
#include "pushmog/planner/fork_push.hpp"
#include "pushmog/planner/gather.hpp"
#include "pushmog/planner/grasp_planner.hpp"
#include "pushmog/planner/world.hpp"

namespace pushmog::planner {

namespace {

// The single-object fallback's search: a candidate the default grid misses may still exist.
GraspParams widened(const GraspParams& params) {
  GraspParams wide = params;
  wide.angles = std::max(wide.angles, 36);
  wide.grid_x = std::max(wide.grid_x, 9);
  wide.grid_y = std::max(wide.grid_y, 9);
  return wide;
}

struct Planner {
  const PlanOptions& options;
  const Interrupt& interrupt;
  World world;
  std::vector<double> d_star;
  Plan plan;
  std::vector<std::pair<int, std::vector<int>>> deferred;  // (cluster, objects) with no clean grasp yet

  void emit_grasp(GraspStep grasp, int cluster) {
    grasp.cluster = cluster;
    for (int id : grasp.objects) world.remove(id);
    plan.steps.emplace_back(std::move(grasp));
  }

  // A grasp for one object that no candidate could take cleanly: across its narrowest width,
  // reported infeasible so that callers see it rather than a silent gap in the plan.
  GraspStep infeasible_grasp(int id) const {
    const ConvexPolygon& p = world.polygon(id);
    const Width w = minimum_width(p);
    GraspStep g;
    g.objects = {id};
    g.center = p.centroid();
    g.jaw_axis = normalize_axis(angle_of(w.normal));
    g.jaw_opening = std::min(options.gripper.max_opening, w.width + 2.0 * options.grasp.pad_clearance);
    g.feasible = false;
    return g;
  }

  // The grasp that lifts the most of `objects` where they now lie. gather takes a pair with
  // pair_grasp or one at a time. Small sets try every
  // subset, largest first (a grasp must lift exactly its subset, so these searches prune
  // hard and stop at the first fully robust candidate); larger ones search for the most at
  // once. An object that no grasp takes with others gets a wider search alone; nullopt when
  // none of them can be grasped cleanly now.
  std::optional<GraspStep> best_grasp(const std::vector<int>& objects) const {
    constexpr std::size_t kSubsetLimit = 4;
    auto search = [&](std::span<const int> allowed, GraspGoal goal, const GraspParams& params) {
      return plan_grasp(world, {allowed, d_star, goal}, options.gripper, params, options.seed, interrupt);
    };
    if (options.policy == Policy::gather && objects.size() == 2) {
      // gather takes a pair its own way or apart, never with a centroid far off the jaw line.
      if (auto g = pair_grasp(world, objects[0], objects[1], d_star, options)) return g;
    } else if (objects.size() > kSubsetLimit) {
      if (auto g = search(objects, GraspGoal::most, options.grasp); g && g->expected_count > 1) return *g;
    } else {
      for (std::size_t k = objects.size(); k >= 2; --k) {
        std::optional<GraspStep> best;
        std::vector<bool> pick(objects.size(), false);
        std::fill(pick.begin(), pick.begin() + static_cast<std::ptrdiff_t>(k), true);
        do {
          std::vector<int> subset;
          for (std::size_t i = 0; i < objects.size(); ++i)
            if (pick[i]) subset.push_back(objects[i]);
          auto g = search(subset, GraspGoal::all, options.grasp);
          if (g && (!best || g->robustness > best->robustness)) best = std::move(g);
        } while ((!best || best->robustness < 1.0) && std::prev_permutation(pick.begin(), pick.end()));
        if (best) return *best;
      }
    }
    const GraspParams wide = widened(options.grasp);
    for (const GraspParams* params : std::array<const GraspParams*, 2>{&options.grasp, &wide}) {
      for (int id : objects) {
        const int single[] = {id};
        if (auto g = search(single, GraspGoal::all, *params)) return g;
      }
    }
    return std::nullopt;
  }

  // Grasps `objects` of `cluster` until none is left or none can be grasped cleanly; those are
  // deferred, since clearing the rest of the table may free room for the pads.
  void grasp_all(std::vector<int> objects, int cluster) {
    while (!objects.empty()) {
      std::optional<GraspStep> g = best_grasp(objects);
      if (!g) {
        deferred.push_back({cluster, std::move(objects)});
        return;
      }
      std::erase_if(objects, [&](int id) { return std::binary_search(g->objects.begin(), g->objects.end(), id); });
      emit_grasp(std::move(*g), cluster);
    }
  }

  // Retries the deferred objects while any of them can now be grasped; what is left gets an
  // infeasible grasp each.
  void grasp_deferred() {
    auto waiting = [&] {
      std::size_t n = 0;
      for (const auto& entry : deferred) n += entry.second.size();
      return n;
    };
    for (std::size_t before = waiting() + 1; waiting() > 0 && waiting() < before;) {
      before = waiting();
      auto retry = std::move(deferred);
      deferred.clear();
      for (auto& [cluster, objects] : retry) grasp_all(std::move(objects), cluster);
    }
    for (auto& [cluster, objects] : deferred) {
      for (int id : objects) emit_grasp(infeasible_grasp(id), cluster);
    }
    deferred.clear();
  }

  int add_cluster(std::vector<int> objects) {
    Cluster c{static_cast<int>(plan.clusters.size()), std::move(objects), 0.0};
    for (int o : c.objects) c.grasp_diameter += d_star[static_cast<std::size_t>(o)];
    plan.clusters.push_back(std::move(c));
    return plan.clusters.back().id;
  }

  // The laid-out pair's pushes, then its grasp at the predicted poses.
  void emit_pair(const PairLayout& layout) {
    const int cluster = add_cluster({std::min(layout.anchor, layout.mover), std::max(layout.anchor, layout.mover)});
    for (PushStep push : layout.pushes) {
      push.cluster = cluster;
      world.translate(layout.mover, push.object_pose_after.position - world.polygon(layout.mover).centroid());
      plan.steps.emplace_back(push);
    }
    const std::vector<int>& pair = plan.clusters.back().objects;
    const auto check = check_grasp(world, layout.grasp, pair, d_star, options.gripper, options.grasp);
    GraspStep grasp;
    grasp.objects = check->targets;
    grasp.center = layout.grasp.center;
    grasp.jaw_axis = layout.grasp.axis;
    grasp.jaw_opening = layout.grasp.opening;
    grasp.expected_count = static_cast<int>(check->targets.size());
    grasp.robustness =
        grasp_robustness(world, layout.grasp, *check, pair, d_star, options.gripper, options.grasp, options.seed);
    grasp.closed_width = check->closed_width;
    emit_grasp(std::move(grasp), cluster);
  }

  // gather: a matching over the table; each matched pair is laid out against the table as it is
  // then (the pairs before it gone) and executed when its push is clear. A pair whose push is
  // blocked is left out of the next matching, until a pair executed meanwhile has cleared the
  // way; what no pair takes is grasped alone, as sog would.
  void gather_all() {
    std::vector<int> left(world.size());
    std::iota(left.begin(), left.end(), 0);
    std::vector<std::pair<int, int>> blocked;
    for (;;) {
      const std::vector<PairChoice> matched = match_pairs(world, left, d_star, blocked, options, interrupt);
      if (matched.empty()) break;
      bool progressed = false;
      for (const PairChoice& pair : matched) {
        if (interrupt && interrupt()) throw PlanningInterrupted();
        if (pair.in_place) {
          emit_grasp(*pair_grasp(world, pair.anchor, pair.mover, d_star, options),
                     add_cluster({std::min(pair.anchor, pair.mover), std::max(pair.anchor, pair.mover)}));
          std::erase_if(left, [&](int id) { return id == pair.anchor || id == pair.mover; });
          progressed = true;
          continue;
        }
        // Worth its pushes when the trip it saves, as likely as the lift predictor says, takes longer
        // (two pushes may not be), and worth a grasp of the two at all. The other way round is tried
        // when this one is not: one way may need two pushes where the other needs one.
        const auto worth = [&](const std::optional<PairLayout>& l) {
          return l && l->lift_probability * options.gather.trip_seconds > l->seconds &&
                 worth_a_pair_grasp(l->lift_probability);
        };
        auto layout = lay_out_pair(world, pair.anchor, pair.mover, d_star, options);
        if (!worth(layout)) layout = lay_out_pair(world, pair.mover, pair.anchor, d_star, options);
        if (!worth(layout)) layout.reset();
        if (!layout) {
          blocked.emplace_back(std::min(pair.anchor, pair.mover), std::max(pair.anchor, pair.mover));
          continue;
        }
        emit_pair(*layout);
        std::erase_if(left, [&](int id) { return id == layout->anchor || id == layout->mover; });
        progressed = true;
      }
      if (progressed) blocked.clear();
    }
    for (int id : left) grasp_all({id}, add_cluster({id}));
    grasp_deferred();
  }

  // Alg. 3 with the grasp in the loop: objects are fork-pushed toward the central one nearest
  // first, and a push is kept only when the objects gathered so far, at their predicted poses,
  // can then be lifted in one grasp; otherwise it is undone and the object is grasped apart.
  void push_and_grasp(const std::vector<int>& members, int cluster) {
    Vec2 mean;
    for (int id : members) mean += world.polygon(id).centroid();
    mean = mean / static_cast<double>(members.size());
    auto distance_to = [&](Vec2 p) {
      return [this, p](int a, int b) {
        const double da = norm(world.polygon(a).centroid() - p), db = norm(world.polygon(b).centroid() - p);
        return da != db ? da < db : a < b;
      };
    };
    const int centre = *std::min_element(members.begin(), members.end(), distance_to(mean));
    const Vec2 target = world.polygon(centre).centroid();
    std::vector<int> pending;
    std::copy_if(members.begin(), members.end(), std::back_inserter(pending), [&](int id) { return id != centre; });
    std::sort(pending.begin(), pending.end(), distance_to(target));

    std::vector<int> group{centre};
    std::optional<GraspStep> group_grasp;
    for (bool progressed = true; progressed;) {
      progressed = false;
      for (auto it = pending.begin(); it != pending.end(); ++it) {
        const int id = *it;
        const PushResult push = plan_fork_push(world, id, target, group, options.gripper, options.push);
        if (push.outcome == PushOutcome::blocked) continue;
        const Vec2 moved = push.step ? push.step->object_pose_after.position - world.polygon(id).centroid() : Vec2{};
        world.translate(id, moved);
        std::vector<int> candidate = group;
        candidate.push_back(id);
        auto grasp = plan_grasp(world, {candidate, d_star, GraspGoal::all}, options.gripper, options.grasp,
                                options.seed, interrupt);
        if (!grasp) {
          world.translate(id, -moved);
          continue;
        }
        if (push.step) {
          PushStep step = *push.step;
          step.cluster = cluster;
          plan.steps.emplace_back(step);
        }
        group = std::move(candidate);
        group_grasp = std::move(grasp);
        pending.erase(it);
        progressed = true;
        break;
      }
    }
    if (group_grasp) {
      emit_grasp(std::move(*group_grasp), cluster);
    } else {
      pending.push_back(centre);
    }
    std::sort(pending.begin(), pending.end());
    grasp_all(std::move(pending), cluster);
  }
};

std::vector<std::vector<int>> clusters_for(const Scene& scene, const PlanOptions& options,
                                           std::span<const double> d_star) {
  std::vector<std::vector<int>> clusters;
  if (options.policy == Policy::sog) {
    for (std::size_t i = 0; i < scene.objects.size(); ++i) clusters.push_back({static_cast<int>(i)});
    return clusters;
  }
  clusters = cluster_objects(scene, d_star, options.clustering, options.gripper.max_opening);
  // Bigger clusters first: each trip that takes several objects also clears room for the
  // pushes that follow. The sort is stable, so ties keep the clustering's order.
  std::stable_sort(clusters.begin(), clusters.end(),
                   [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return clusters;
}

std::vector<Cluster> numbered(const std::vector<std::vector<int>>& members, std::span<const double> d_star) {
  std::vector<Cluster> clusters;
  for (std::size_t k = 0; k < members.size(); ++k) {
    Cluster c{static_cast<int>(k), members[k], 0.0};
    for (int o : c.objects) c.grasp_diameter += d_star[static_cast<std::size_t>(o)];
    clusters.push_back(std::move(c));
  }
  return clusters;
}

Plan finished(Planner& p) {
  PlanMetrics& m = p.plan.metrics;
  m.clusters = static_cast<int>(p.plan.clusters.size());
  int lifted = 0;
  for (const Step& step : p.plan.steps) {
    if (std::holds_alternative<PushStep>(step)) {
      ++m.pushes;
    } else {
      const auto& g = std::get<GraspStep>(step);
      ++m.trips;
      lifted += g.expected_count;
      if (!g.feasible) ++m.infeasible_grasps;
    }
  }
  m.expected_opt = m.trips > 0 ? static_cast<double>(lifted) / m.trips : 0.0;
  return std::move(p.plan);
}

// Works through the clusters in order (pushing first when `push` is set), then the deferred
// objects, and fills in the metrics.
Plan run(Planner& p, std::vector<Cluster> clusters, bool push) {
  p.plan.clusters = std::move(clusters);
  for (const Cluster& cluster : p.plan.clusters) {
    if (p.interrupt && p.interrupt()) throw PlanningInterrupted();
    if (push && cluster.objects.size() > 1) {
      p.push_and_grasp(cluster.objects, cluster.id);
    } else {
      p.grasp_all(cluster.objects, cluster.id);
    }
  }
  if (p.interrupt && p.interrupt()) throw PlanningInterrupted();
  p.grasp_deferred();
  return finished(p);
}

}  // namespace

std::vector<Cluster> plan_clusters(const Scene& scene, const PlanOptions& options, const Interrupt& interrupt) {
  options.validate();
  // gather's groups come out of laying out its pushes: they are its plan's clusters.
  if (options.policy == Policy::gather) return make_plan(scene, options, interrupt).clusters;
  const std::vector<double> d_star = minimum_grasp_diameters(scene);
  return numbered(clusters_for(scene, options, d_star), d_star);
}

Plan make_plan(const Scene& scene, const PlanOptions& options, const Interrupt& interrupt) {
  options.validate();
  Planner p{options, interrupt, World(scene), minimum_grasp_diameters(scene), {}, {}};
  p.plan.policy = options.policy;
  if (options.policy == Policy::gather) {
    p.gather_all();
    return finished(p);
  }
  auto clusters = numbered(clusters_for(scene, options, p.d_star), p.d_star);
  return run(p, std::move(clusters), options.policy == Policy::push_mog);
}

Plan plan_grasps(const Scene& scene, const std::vector<std::vector<int>>& clusters, const PlanOptions& options,
                 const Interrupt& interrupt) {
  options.validate();
  std::vector<int> owner(scene.objects.size(), -1);
  std::vector<std::vector<int>> members = clusters;
  for (std::size_t k = 0; k < members.size(); ++k) {
    const std::string name = "clusters[" + std::to_string(k) + "]";
    if (members[k].empty()) throw std::invalid_argument(name + ": must name at least one object");
    for (int o : members[k]) {
      if (o < 0 || static_cast<std::size_t>(o) >= scene.objects.size()) {
        throw std::invalid_argument(name + ": object index " + std::to_string(o) + " is not in the scene");
      }
      int& first = owner[static_cast<std::size_t>(o)];
      if (first >= 0) {
        throw std::invalid_argument(name + ": object '" + scene.objects[static_cast<std::size_t>(o)].id +
                                    "' is already in clusters[" + std::to_string(first) + "]");
      }
      first = static_cast<int>(k);
    }
    std::sort(members[k].begin(), members[k].end());
  }
  Planner p{options, interrupt, World(scene), minimum_grasp_diameters(scene), {}, {}};
  p.plan.policy = options.policy;
  // Objects in no cluster stay on the table, obstacles that the grasps must clear.
  return run(p, numbered(members, p.d_star), false);
}

std::int64_t widest_grasp_search_work(const PlanOptions& options) {
  return grasp_search_work(widened(options.grasp));
}

PredictedScenes predict_scenes(const Scene& scene, const Plan& plan) {
  PredictedScenes out;
  std::vector<Pose> poses;
  poses.reserve(scene.objects.size());
  for (const Object& o : scene.objects) poses.push_back({o.polygon.centroid(), 0.0});
  std::vector<bool> removed(scene.objects.size(), false);
  for (const Step& step : plan.steps) {
    if (const auto* push = std::get_if<PushStep>(&step)) {
      poses[static_cast<std::size_t>(push->object)] = push->object_pose_after;
    } else {
      for (int id : std::get<GraspStep>(step).objects) removed[static_cast<std::size_t>(id)] = true;
    }
    out.poses.push_back(poses);
    out.removed.push_back(removed);
  }
  return out;
}

}  // namespace pushmog::planner
