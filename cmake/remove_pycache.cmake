# Removes every __pycache__ folder under DIR, at any depth (the add-on has subpackages).
# Run as: cmake -DDIR=... -P remove_pycache.cmake
file(GLOB_RECURSE caches LIST_DIRECTORIES true "${DIR}/*")
list(FILTER caches INCLUDE REGEX "/__pycache__$")
if(caches)
  file(REMOVE_RECURSE ${caches})
endif()
