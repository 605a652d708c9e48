#include "sim/render/gl_context.h"

#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "sim/render/gl_backend_abi.h"

#ifndef TB_GL_BACKEND_DEFAULT
#define TB_GL_BACKEND_DEFAULT "osmesa"
#endif
#ifndef TB_GL_PLUGIN_DIR
#define TB_GL_PLUGIN_DIR ""
#endif

namespace tb {
namespace {

constexpr unsigned int kGlVendor = 0x1F00, kGlRenderer = 0x1F01, kGlVersion = 0x1F02;

struct LoadedPlugin {
  std::string name;
  std::string path;
  void* handle = nullptr;
  const TbGlBackendApi* api = nullptr;
};

std::mutex& PluginMutex() {
  static std::mutex m;
  return m;
}
LoadedPlugin& Plugin() {
  static LoadedPlugin p;
  return p;
}

std::string ExeDir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

std::vector<std::string> CandidatePaths(const std::string& file) {
  std::vector<std::string> out;
  if (const char* dir = std::getenv("TB_GL_BACKEND_DIR"); dir != nullptr && *dir != '\0') {
    out.push_back(std::string(dir) + "/" + file);
  }
  if (*TB_GL_PLUGIN_DIR != '\0') out.push_back(std::string(TB_GL_PLUGIN_DIR) + "/" + file);
  if (const std::string exe = ExeDir(); !exe.empty()) {
    out.push_back(exe + "/" + file);
    out.push_back(exe + "/../lib/" + file);
  }
  out.push_back(file);  // the dynamic linker's own search (LD_LIBRARY_PATH, rpath, system dirs)
  return out;
}

// Loads the plug-in for `name` (resolved) unless it is already loaded; the caller holds PluginMutex().
const TbGlBackendApi* LoadPluginLocked(const std::string& name) {
  LoadedPlugin& p = Plugin();
  if (p.api != nullptr) {
    if (p.name == name) return p.api;
    throw std::runtime_error(
        "GL back-end '" + name + "' requested, but this process already uses '" + p.name + "' (" + p.path +
        "): MuJoCo's GL loader binds to one platform per process, so use one back-end per process "
        "(set TB_GL_BACKEND or the render options' gl_backend consistently, or run another process)");
  }
  if (name == "osmesa" && dlsym(RTLD_DEFAULT, "eglGetProcAddress") != nullptr) {
    // MuJoCo would take EGL's GetProcAddress with an OSMesa context current: "gladLoadGL error".
    throw std::runtime_error(
        "GL back-end 'osmesa' requested, but libEGL is already loaded into this process's global symbol "
        "table (linked in by some library); MuJoCo's GL loader would pick EGL. Use TB_GL_BACKEND=egl, or "
        "do not link libEGL");
  }
  const std::string file = "libtb_gl_" + name + ".so";
  std::string tried;
  void* handle = nullptr;
  std::string path;
  for (const std::string& candidate : CandidatePaths(file)) {
    if (candidate.find('/') != std::string::npos && !std::filesystem::exists(candidate)) {
      tried += "\n  " + candidate + ": no such file";
      continue;
    }
    // RTLD_GLOBAL: MuJoCo's loader looks the platform's GetProcAddress up in the global symbol table
    // first; a local load would leave it to find GLX (pulled in by OpenCV) instead.
    handle = dlopen(candidate.c_str(), RTLD_NOW | RTLD_GLOBAL);
    if (handle != nullptr) {
      path = candidate;
      break;
    }
    const char* why = dlerror();
    tried += "\n  " + candidate + ": " + (why != nullptr ? why : "dlopen failed");
  }
  if (handle == nullptr) {
    throw std::runtime_error("GL back-end '" + name + "': cannot load " + file + " (build the tb_gl_" + name +
                             " target, or set TB_GL_BACKEND_DIR); tried:" + tried);
  }
  auto entry = reinterpret_cast<TbGlBackendEntryFn>(dlsym(handle, TB_GL_BACKEND_ENTRY));
  const TbGlBackendApi* api = entry != nullptr ? entry() : nullptr;
  if (api == nullptr || api->abi_version != TB_GL_BACKEND_ABI_VERSION || api->name == nullptr || name != api->name) {
    throw std::runtime_error("GL back-end plug-in " + path +
                             ": missing " TB_GL_BACKEND_ENTRY "(), wrong ABI version (expected " +
                             std::to_string(TB_GL_BACKEND_ABI_VERSION) + ") or wrong name (expected '" + name + "')");
  }
  if (dlsym(RTLD_DEFAULT, api->proc_address_symbol) == nullptr) {
    throw std::runtime_error("GL back-end plug-in " + path + ": " + api->proc_address_symbol +
                             " is not in the global symbol table after loading; MuJoCo could not find it");
  }
  p.name = name;
  p.path = path;
  p.handle = handle;  // never closed: MuJoCo keeps the function pointers it loaded from it
  p.api = api;
  return api;
}

}  // namespace

std::string ResolveGlBackendName(const std::string& requested) {
  std::string name = requested, source = "the render options' gl_backend";
  if (name.empty()) {
    const char* env = std::getenv("TB_GL_BACKEND");
    if (env != nullptr && *env != '\0') {
      name = env;
      source = "the environment variable TB_GL_BACKEND";
    } else {
      name = TB_GL_BACKEND_DEFAULT;
      source = "the build default (CMake TB_GL_BACKEND)";
    }
  }
  if (name != "osmesa" && name != "egl") {
    throw std::runtime_error("unknown GL back-end '" + name + "' (from " + source + "); expected 'osmesa' or 'egl'");
  }
  return name;
}

std::string LoadedGlBackend() {
  std::lock_guard<std::mutex> lock(PluginMutex());
  return Plugin().name;
}

std::unique_ptr<GlContext> GlContext::Create(const std::string& backend) {
  const std::string name = ResolveGlBackendName(backend);
  const TbGlBackendApi* api = nullptr;
  {
    std::lock_guard<std::mutex> lock(PluginMutex());
    api = LoadPluginLocked(name);
  }
  char err[1024] = {0};
  void* handle = api->create(err, sizeof(err));
  if (handle == nullptr) {
    throw std::runtime_error("GL back-end '" + name + "': cannot create an off-screen context: " + err);
  }
  return std::unique_ptr<GlContext>(new GlContext(api, handle, name));
}

GlContext::GlContext(const TbGlBackendApi* api, void* handle, std::string backend)
    : api_(api), handle_(handle), backend_(std::move(backend)) {}

GlContext::~GlContext() { api_->destroy(handle_); }

void GlContext::MakeCurrent() {
  char err[512] = {0};
  if (!api_->make_current(handle_, err, sizeof(err))) {
    throw std::runtime_error("GL back-end '" + backend_ + "': " + err);
  }
}

std::string GlContext::GlString(unsigned int which) const {
  const char* s = api_->gl_string(handle_, which);
  return s != nullptr ? s : "";
}
std::string GlContext::vendor() const { return GlString(kGlVendor); }
std::string GlContext::renderer() const { return GlString(kGlRenderer); }
std::string GlContext::version() const { return GlString(kGlVersion); }

}  // namespace tb
