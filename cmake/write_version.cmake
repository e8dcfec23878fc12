# Writes the release number (the VERSION file at the repository root) into the assembled
# add-on: bl_info's "version" tuple in __init__.py (Blender 3.4's legacy add-ons) and the
# extension manifest's version (Blender 4.2+). The source tree keeps whatever it has there.
# Run as: cmake -DADDON_DIR=... -DVERSION=0.1.0 -P write_version.cmake
if(NOT VERSION MATCHES "^([0-9]+)\\.([0-9]+)\\.([0-9]+)$")
  message(FATAL_ERROR "VERSION must be MAJOR.MINOR.PATCH, not '${VERSION}'")
endif()
set(tuple "(${CMAKE_MATCH_1}, ${CMAKE_MATCH_2}, ${CMAKE_MATCH_3})")

# Replaces the first match of `pattern` in `file` by `replacement`; a file without one is an
# error, so that a changed layout is noticed rather than shipped with a stale version.
function(replace_once file pattern replacement)
  file(READ "${file}" text)
  string(REGEX MATCH "${pattern}" found "${text}")
  if(NOT found)
    message(FATAL_ERROR "${file}: no line matches '${pattern}' to write version ${VERSION} into")
  endif()
  string(FIND "${text}" "${found}" at)
  string(LENGTH "${found}" length)
  string(SUBSTRING "${text}" 0 ${at} before)
  math(EXPR rest "${at} + ${length}")
  string(SUBSTRING "${text}" ${rest} -1 after)
  file(WRITE "${file}" "${before}${replacement}${after}")
endfunction()

replace_once("${ADDON_DIR}/__init__.py" "\"version\": \\([^)]*\\)," "\"version\": ${tuple},")
replace_once("${ADDON_DIR}/blender_manifest.toml" "\nversion = \"[^\"]*\"" "\nversion = \"${VERSION}\"")
