# Debian's Emscripten 3.1.6 toolchain plus the two fixes it needs with Node 20
# (see docs/toolchain.md): emcc's JS optimiser finds Debian's node-acorn only with
# NODE_PATH set *at link time*, which ENV{NODE_PATH} here would not do; and
# emcmake's default test emulator passes a flag Node 20 rejects.
include(/usr/share/emscripten/cmake/Modules/Platform/Emscripten.cmake)
set(CMAKE_CXX_LINKER_LAUNCHER ${CMAKE_COMMAND} -E env NODE_PATH=/usr/share/nodejs)
set(CMAKE_C_LINKER_LAUNCHER ${CMAKE_COMMAND} -E env NODE_PATH=/usr/share/nodejs)
set(CMAKE_CROSSCOMPILING_EMULATOR node --no-experimental-fetch CACHE STRING "" FORCE)
