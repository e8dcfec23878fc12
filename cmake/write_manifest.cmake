# Writes the extension manifest of the assembled add-on with the platform this build's native
# module runs on (a manifest that names another platform would be refused by Blender, or worse,
# accepted there without a loadable module). Run as: cmake -DMANIFEST=... -DPLATFORM=... -P
file(READ "${MANIFEST}" text)
string(REGEX REPLACE "platforms = \\[[^]]*\\]" "platforms = [\"${PLATFORM}\"]" text "${text}")
file(WRITE "${MANIFEST}" "${text}")
