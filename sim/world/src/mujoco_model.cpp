#include "pushmog/sim/mujoco_model.hpp"

#include <array>
#include <cstring>

namespace pushmog::sim {

namespace {

struct VfsDeleter {
  void operator()(mjVFS* vfs) const {
    mj_deleteVFS(vfs);
    delete vfs;
  }
};

constexpr const char* kModelFile = "model.xml";

}  // namespace

ModelPtr load_model(const std::string& mjcf) {
  // mjVFS holds its file table inline (about 2 MB): too big for the stack.
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), kModelFile, static_cast<int>(mjcf.size())) != 0) {
    throw ModelError("MuJoCo: cannot allocate the in-memory model file");
  }
  const int slot = mj_findFileVFS(vfs.get(), kModelFile);
  std::memcpy(vfs->filedata[slot], mjcf.data(), mjcf.size());
  std::array<char, 1024> error{};
  ModelPtr model(mj_loadXML(kModelFile, vfs.get(), error.data(), static_cast<int>(error.size())));
  if (!model) throw ModelError(std::string("MuJoCo: ") + error.data());
  return model;
}

DataPtr make_data(const mjModel& model) {
  DataPtr data(mj_makeData(&model));
  if (!data) throw ModelError("MuJoCo: cannot allocate the simulation data");
  return data;
}

}  // namespace pushmog::sim
