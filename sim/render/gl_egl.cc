// EGL back-end plug-in (libtb_gl_egl.so): a window-system-free desktop-GL compatibility context.
//
// Display: EGL_PLATFORM_DEVICE_EXT (first device that gives a context; a GPU where the driver offers one,
// Mesa's software device otherwise), then EGL_PLATFORM_SURFACELESS_MESA. TB_EGL_PLATFORM=device or
// surfaceless forces one; TB_EGL_DEVICE=<index> picks a device. Plain eglGetDisplay(EGL_DEFAULT_DISPLAY)
// is not used: it needs X (or EGL_PLATFORM=surfaceless) and fails on a headless machine.
// The context is made current with no surface (EGL_KHR_surfaceless_context); MuJoCo draws into its
// own framebuffer object. glGetString is fetched with eglGetProcAddress so that this plug-in links
// only libEGL.
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "sim/render/gl_backend_abi.h"

namespace {

struct EglContext {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  std::string where;  // "device 0", "surfaceless"
};

void SetError(char* err, size_t err_size, const std::string& what) {
  if (err != nullptr && err_size > 0) std::snprintf(err, err_size, "%s", what.c_str());
}

std::string EglErrorName(EGLint e) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "EGL error 0x%04X", static_cast<unsigned>(e));
  return buf;
}

// Initialises `display` and creates a compatibility-profile desktop-GL context on it; appends the
// reason to `why` on failure. A display is never terminated: EGL shares one per device per process,
// and terminating it would invalidate every other context on it.
bool MakeContextOn(EGLDisplay display, const std::string& where, EglContext* out, std::string* why) {
  EGLint major = 0, minor = 0;
  if (display == EGL_NO_DISPLAY || !eglInitialize(display, &major, &minor)) {
    *why += where + ": eglInitialize failed (" + EglErrorName(eglGetError()) + "); ";
    return false;
  }
  if (!eglBindAPI(EGL_OPENGL_API)) {
    *why += where + ": eglBindAPI(EGL_OPENGL_API) failed; ";
    return false;
  }
  // EGL_SURFACE_TYPE 0: any config (the default, EGL_WINDOW_BIT, matches none without a window system).
  const EGLint config_attribs[] = {EGL_SURFACE_TYPE,
                                   0,
                                   EGL_RED_SIZE,
                                   8,
                                   EGL_GREEN_SIZE,
                                   8,
                                   EGL_BLUE_SIZE,
                                   8,
                                   EGL_DEPTH_SIZE,
                                   24,
                                   EGL_STENCIL_SIZE,
                                   8,
                                   EGL_RENDERABLE_TYPE,
                                   EGL_OPENGL_BIT,
                                   EGL_NONE};
  EGLConfig config = nullptr;
  EGLint n = 0;
  if (!eglChooseConfig(display, config_attribs, &config, 1, &n) || n < 1) {
    *why += where + ": no RGB8/depth24 desktop-GL config; ";
    return false;
  }
  // MuJoCo needs a compatibility profile. The profile mask is only honoured with a version >= 3.2;
  // without one, Mesa gives its highest compatibility version, so try both.
  const EGLint compat_attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                   3,
                                   EGL_CONTEXT_MINOR_VERSION,
                                   2,
                                   EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                   EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT,
                                   EGL_NONE};
  EGLContext ctx = eglCreateContext(display, config, EGL_NO_CONTEXT, compat_attribs);
  if (ctx == EGL_NO_CONTEXT) ctx = eglCreateContext(display, config, EGL_NO_CONTEXT, nullptr);
  if (ctx == EGL_NO_CONTEXT) {
    *why += where + ": eglCreateContext failed (" + EglErrorName(eglGetError()) + "); ";
    return false;
  }
  if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx)) {
    *why += where + ": eglMakeCurrent without a surface failed (" + EglErrorName(eglGetError()) + "); ";
    eglDestroyContext(display, ctx);
    return false;
  }
  out->display = display;
  out->context = ctx;
  out->where = where;
  return true;
}

bool TryDevices(EglContext* out, std::string* why) {
  auto query_devices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  auto get_platform_display =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (query_devices == nullptr || get_platform_display == nullptr) {
    *why += "device platform: EGL_EXT_device_enumeration/platform_base not available; ";
    return false;
  }
  EGLDeviceEXT devices[16];
  EGLint count = 0;
  if (!query_devices(16, devices, &count) || count < 1) {
    *why += "device platform: no EGL devices; ";
    return false;
  }
  int only = -1;
  if (const char* env = std::getenv("TB_EGL_DEVICE"); env != nullptr && *env != '\0') only = std::atoi(env);
  for (EGLint i = 0; i < count; ++i) {
    if (only >= 0 && i != only) continue;
    EGLDisplay display = get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
    if (MakeContextOn(display, "device " + std::to_string(i), out, why)) return true;
  }
  return false;
}

bool TrySurfaceless(EglContext* out, std::string* why) {
  auto get_platform_display =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (get_platform_display == nullptr) {
    *why += "surfaceless platform: eglGetPlatformDisplayEXT not available; ";
    return false;
  }
  EGLDisplay display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  return MakeContextOn(display, "surfaceless", out, why);
}

int MakeCurrent(void* handle, char* err, size_t err_size) {
  auto* c = static_cast<EglContext*>(handle);
  if (c == nullptr || c->context == EGL_NO_CONTEXT) {
    SetError(err, err_size, "EGL: null context");
    return 0;
  }
  if (eglGetCurrentContext() == c->context) return 1;
  if (!eglMakeCurrent(c->display, EGL_NO_SURFACE, EGL_NO_SURFACE, c->context)) {
    SetError(err, err_size, "EGL: eglMakeCurrent failed (" + EglErrorName(eglGetError()) + ")");
    return 0;
  }
  return 1;
}

void* Create(char* err, size_t err_size) {
  const char* env = std::getenv("TB_EGL_PLATFORM");
  const std::string platform = env != nullptr ? env : "";
  if (!platform.empty() && platform != "device" && platform != "surfaceless") {
    SetError(err, err_size, "EGL: TB_EGL_PLATFORM='" + platform + "' is not one of 'device', 'surfaceless' (or unset)");
    return nullptr;
  }
  auto* c = new EglContext;
  std::string why;
  bool ok = false;
  if (platform.empty() || platform == "device") ok = TryDevices(c, &why);
  if (!ok && (platform.empty() || platform == "surfaceless")) ok = TrySurfaceless(c, &why);
  if (!ok) {
    SetError(err, err_size, "EGL: no usable display: " + why);
    delete c;
    return nullptr;
  }
  return c;
}

void Destroy(void* handle) {
  auto* c = static_cast<EglContext*>(handle);
  if (c == nullptr) return;
  if (eglGetCurrentContext() == c->context) {
    eglMakeCurrent(c->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  }
  eglDestroyContext(c->display, c->context);
  // No eglTerminate: the display is shared by every context on the same device in this process, and
  // terminating it would invalidate the others.
  delete c;
}

const char* GlString(void* handle, unsigned int which) {
  using GetStringFn = const unsigned char* (*)(unsigned int);
  static const auto get_string = reinterpret_cast<GetStringFn>(eglGetProcAddress("glGetString"));
  if (get_string == nullptr || !MakeCurrent(handle, nullptr, 0)) return nullptr;
  return reinterpret_cast<const char*>(get_string(which));
}

const TbGlBackendApi kApi = {
    TB_GL_BACKEND_ABI_VERSION, "egl", "eglGetProcAddress", &Create, &MakeCurrent, &Destroy, &GlString};

}  // namespace

extern "C" __attribute__((visibility("default"))) const TbGlBackendApi* tb_gl_backend(void) { return &kApi; }
