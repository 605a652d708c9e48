/* The C interface between the renderer and an off-screen GL back-end plug-in (libtb_gl_osmesa.so,
 * libtb_gl_egl.so). Each plug-in links exactly one GL platform library and exports one symbol,
 * tb_gl_backend(), returning a static table of functions. The renderer dlopen()s exactly one plug-in per
 * process (see README.md: MuJoCo's GL loader binds to one platform per process).
 *
 * Contract for every function: called on the thread that renders; on failure returns 0/NULL and writes
 * a NUL-terminated reason of at most err_size bytes into err. Plain C so that the ABI does not depend
 * on the C++ standard library of either side. */
#ifndef TB_SIM_RENDER_GL_BACKEND_ABI_H_
#define TB_SIM_RENDER_GL_BACKEND_ABI_H_

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Bump when the table below changes; the loader refuses a plug-in with another version. */
#define TB_GL_BACKEND_ABI_VERSION 1

/* The exported entry point's name, for dlsym. */
#define TB_GL_BACKEND_ENTRY "tb_gl_backend"

typedef struct TbGlBackendApi {
  int abi_version;  /* TB_GL_BACKEND_ABI_VERSION */
  const char* name; /* "osmesa" or "egl" */
  /* The platform's GetProcAddress symbol that MuJoCo's loader will look up in the global symbol table
     ("OSMesaGetProcAddress", "eglGetProcAddress"). */
  const char* proc_address_symbol;
  /* Creates a compatibility-profile GL context and makes it current on the calling thread. */
  void* (*create)(char* err, size_t err_size);
  /* Makes ctx current on the calling thread; 1 on success. */
  int (*make_current)(void* ctx, char* err, size_t err_size);
  /* Releases ctx (if current, it is made non-current first). NULL is ignored. */
  void (*destroy)(void* ctx);
  /* glGetString(which) on ctx (made current first); NULL if unavailable. */
  const char* (*gl_string)(void* ctx, unsigned int which);
} TbGlBackendApi;

typedef const TbGlBackendApi* (*TbGlBackendEntryFn)(void);

#ifdef __cplusplus
}
#endif

#endif /* TB_SIM_RENDER_GL_BACKEND_ABI_H_ */
