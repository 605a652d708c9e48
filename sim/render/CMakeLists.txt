# Off-screen rendering: GL back-end plug-ins, the MuJoCo renderer, the simulated stereo camera, and the
# MuJoCo-free calibration file I/O. Design and rationale: README.md in this folder.

# Stereo calibration <-> cv::FileStorage lives in devices/drivers (tb_drivers): drivers for real rigs use it.

# --- GL back-end plug-ins: each links one GL platform library and is dlopen()ed at run time --------
set(TB_GL_PLUGIN_DIR ${CMAKE_BINARY_DIR}/lib)
set(tb_gl_plugins "")

pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
if(OSMESA_FOUND)
  add_library(tb_gl_osmesa MODULE gl_osmesa.cc)
  target_link_libraries(tb_gl_osmesa PRIVATE PkgConfig::OSMESA tb_warnings)
  list(APPEND tb_gl_plugins tb_gl_osmesa)
else()
  message(WARNING "osmesa (libosmesa6-dev) not found: the 'osmesa' GL back-end will not be built")
endif()

find_package(OpenGL COMPONENTS EGL)
if(OpenGL_EGL_FOUND)
  add_library(tb_gl_egl MODULE gl_egl.cc)
  target_link_libraries(tb_gl_egl PRIVATE OpenGL::EGL tb_warnings)
  list(APPEND tb_gl_plugins tb_gl_egl)
else()
  message(WARNING "EGL (libegl-dev) not found: the 'egl' GL back-end will not be built")
endif()

foreach(plugin ${tb_gl_plugins})
  target_include_directories(${plugin} PRIVATE ${PROJECT_SOURCE_DIR})
  # Only tb_gl_backend() is exported; PREFIX keeps the lib prefix for MODULE targets.
  set_target_properties(${plugin} PROPERTIES
    PREFIX "lib"
    LIBRARY_OUTPUT_DIRECTORY ${TB_GL_PLUGIN_DIR}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
endforeach()
# An installed testbed (apps/CMakeLists.txt) finds them in <prefix>/bin/../lib/ (gl_context.cc).
if(tb_gl_plugins)
  install(TARGETS ${tb_gl_plugins} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endif()

# --- renderer + simulated stereo camera (links neither libOSMesa nor libEGL) ----------------------
tb_add_library(tb_render
  SOURCES gl_context.cc render_convert.cc renderer.cc camera_model.cc sim_stereo_camera.cc image_realism.cc
  DEPS tb_sim tb_drivers mujoco::mujoco opencv_core opencv_imgproc opencv_calib3d ${CMAKE_DL_LIBS})
target_compile_definitions(tb_render PRIVATE
  TB_GL_BACKEND_DEFAULT="${TB_GL_BACKEND}"
  TB_GL_PLUGIN_DIR="${TB_GL_PLUGIN_DIR}")
if(tb_gl_plugins)
  # Anything that links tb_render needs a plug-in at run time; build them first.
  add_dependencies(tb_render ${tb_gl_plugins})
endif()

# Renders a scene's stereo pair, depth and segmentation to PNG files, for people to look at.
add_executable(tb_render_scene render_scene_main.cc)
target_link_libraries(tb_render_scene PRIVATE tb_render opencv_imgcodecs tb_warnings)
target_compile_definitions(tb_render_scene PRIVATE TB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(tb_gl_plugins)
  add_dependencies(tb_render_scene ${tb_gl_plugins})
endif()
