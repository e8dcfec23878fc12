# The pybind11 module, built for the Python that the target Blender runs, and the add-on folder
# `livecanvas` assembled around it (build/blender_scripts/addons/livecanvas) plus two installable
# zips of the same files: build/livecanvas.zip, a legacy add-on (the folder inside; Blender 3.4+,
# Preferences > Add-ons > Install), and build/livecanvas-extension.zip, a Blender 4.2+ extension
# (blender_manifest.toml at the top; Preferences > Get Extensions > Install from Disk).
find_package(Python3 ${LIVECANVAS_PYTHON_VERSION} EXACT REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)

# A unique name: no other add-on or package ships a module called this.
pybind11_add_module(livecanvas_native MODULE
  native/python/module.cpp
  native/python/converters.cpp
  native/python/bind_mesh.cpp
  native/python/bind_deform.cpp
  native/python/bind_particles.cpp
  native/python/bind_planning.cpp
  native/python/bind_raster.cpp
  native/python/bind_host.cpp
  native/python/bind_scissors.cpp
  native/python/bind_cancel.cpp)
target_link_libraries(livecanvas_native PRIVATE livecanvas_core livecanvas_host)
# livecanvas_native.__version__, from the VERSION file.
target_compile_definitions(livecanvas_native PRIVATE LIVECANVAS_VERSION="${PROJECT_VERSION}")

set(LIVECANVAS_ADDON_DIR ${CMAKE_BINARY_DIR}/blender_scripts/addons/livecanvas)
set_target_properties(livecanvas_native PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${LIVECANVAS_ADDON_DIR})

# The extension platform of this build (Blender's names), written into the manifest.
if(WIN32)
  set(LIVECANVAS_PLATFORM windows-x64)
elseif(APPLE AND CMAKE_SYSTEM_PROCESSOR MATCHES "arm64|aarch64")
  set(LIVECANVAS_PLATFORM macos-arm64)
elseif(APPLE)
  set(LIVECANVAS_PLATFORM macos-x64)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "aarch64|arm64")
  set(LIVECANVAS_PLATFORM linux-arm64)
else()
  set(LIVECANVAS_PLATFORM linux-x64)
endif()

file(GLOB_RECURSE LIVECANVAS_ADDON_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/addon/livecanvas/*.py ${CMAKE_SOURCE_DIR}/addon/livecanvas/*.toml)
add_custom_target(addon ALL
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${CMAKE_SOURCE_DIR}/addon/livecanvas ${LIVECANVAS_ADDON_DIR}
  COMMAND ${CMAKE_COMMAND} -DSOURCE=${CMAKE_SOURCE_DIR}/addon/livecanvas -DDIR=${LIVECANVAS_ADDON_DIR}
          -P ${CMAKE_SOURCE_DIR}/cmake/prune_addon.cmake
  COMMAND ${CMAKE_COMMAND} -DMANIFEST=${LIVECANVAS_ADDON_DIR}/blender_manifest.toml -DPLATFORM=${LIVECANVAS_PLATFORM}
          -P ${CMAKE_SOURCE_DIR}/cmake/write_manifest.cmake
  COMMAND ${CMAKE_COMMAND} -DADDON_DIR=${LIVECANVAS_ADDON_DIR} -DVERSION=${PROJECT_VERSION}
          -P ${CMAKE_SOURCE_DIR}/cmake/write_version.cmake
  COMMAND ${CMAKE_COMMAND} -E chdir ${CMAKE_BINARY_DIR}/blender_scripts/addons
          ${CMAKE_COMMAND} -E tar cf ${CMAKE_BINARY_DIR}/livecanvas.zip --format=zip livecanvas
  COMMAND ${CMAKE_COMMAND} -E rm -f ${CMAKE_BINARY_DIR}/livecanvas-extension.zip
  COMMAND ${CMAKE_COMMAND} -E chdir ${LIVECANVAS_ADDON_DIR}
          ${CMAKE_COMMAND} -E tar cf ${CMAKE_BINARY_DIR}/livecanvas-extension.zip --format=zip .
  DEPENDS livecanvas_native ${LIVECANVAS_ADDON_SOURCES}
  COMMENT "Assembling the livecanvas add-on, livecanvas.zip and livecanvas-extension.zip"
  VERBATIM)
