// An off-screen OpenGL context from a run-time-loaded back-end plug-in (OSMesa or EGL).
//
// Why plug-ins: MuJoCo 2.2.2's GL loader binds its function pointers once per process, to the first
// platform it finds (eglGetProcAddress, then OSMesaGetProcAddress, then GLX), so an OSMesa program that
// also loads libEGL renders nothing ("gladLoadGL error"). The renderer therefore links neither library:
// it dlopen()s exactly one of libtb_gl_osmesa.so / libtb_gl_egl.so (RTLD_GLOBAL, so MuJoCo's loader sees
// that platform's symbols) and keeps it for the life of the process.
//
// Back-end choice, first that is set: the `backend` argument, $TB_GL_BACKEND, the build default
// (CMake TB_GL_BACKEND, "osmesa"). Any number of contexts of the loaded back-end may exist; asking for
// the other back-end afterwards throws std::runtime_error naming both (it cannot work in this process).
// Plug-in search: $TB_GL_BACKEND_DIR, the build's plug-in directory, <exe dir>, <exe dir>/../lib, then
// the dynamic linker's path.
//
// A context is used from one thread at a time; MakeCurrent() binds it to the calling thread.
#pragma once

#include <memory>
#include <string>

struct TbGlBackendApi;

namespace tb {

// "osmesa" or "egl": the explicit choice if non-empty, else $TB_GL_BACKEND, else the build default.
// Throws std::runtime_error naming the source of the value if it is neither.
std::string ResolveGlBackendName(const std::string& requested);

// The back-end loaded into this process, or "" if none yet.
std::string LoadedGlBackend();

class GlContext {
 public:
  // Loads the back-end if needed, creates a context and makes it current. Throws std::runtime_error
  // (unknown name, plug-in not found, other back-end already loaded, context creation failed).
  static std::unique_ptr<GlContext> Create(const std::string& backend = "");
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  // Binds the context to the calling thread; throws std::runtime_error on failure.
  void MakeCurrent();
  const std::string& backend() const { return backend_; }
  // GL_VENDOR / GL_RENDERER / GL_VERSION strings, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  std::string vendor() const;
  std::string renderer() const;
  std::string version() const;

 private:
  GlContext(const TbGlBackendApi* api, void* handle, std::string backend);
  std::string GlString(unsigned int which) const;

  const TbGlBackendApi* api_;
  void* handle_;
  std::string backend_;
};

}  // namespace tb
