# Keeps the assembled add-on folder DIR a copy of SOURCE: removes every __pycache__ folder, and
# every Python file or folder that SOURCE no longer has (a module moved or deleted must not stay
# importable from an old build). The native module, built into DIR, stays.
# Run as: cmake -DSOURCE=... -DDIR=... -P prune_addon.cmake
file(GLOB_RECURSE entries LIST_DIRECTORIES true "${DIR}/*")
foreach(entry IN LISTS entries)
  if(NOT EXISTS "${entry}")
    continue()  # inside a folder removed already
  endif()
  file(RELATIVE_PATH relative "${DIR}" "${entry}")
  if(entry MATCHES "/__pycache__$")
    file(REMOVE_RECURSE "${entry}")
  elseif(NOT relative MATCHES "livecanvas_native" AND NOT EXISTS "${SOURCE}/${relative}")
    file(REMOVE_RECURSE "${entry}")
  endif()
endforeach()
