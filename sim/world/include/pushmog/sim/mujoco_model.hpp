// Owning handles for a MuJoCo model and its data, and loading a model from MJCF text in memory.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

#include <mujoco/mujoco.h>

namespace pushmog::sim {

// MuJoCo refused the model; the message is MuJoCo's compiler error.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// Compiles `mjcf` through a virtual file system, never touching the disk. Throws ModelError.
ModelPtr load_model(const std::string& mjcf);
DataPtr make_data(const mjModel& model);

}  // namespace pushmog::sim
