# Fails when any tracked C++/CUDA source differs from clang-format's output.
file(GLOB_RECURSE sources RELATIVE ${SRC}
     ${SRC}/marcher/*.h ${SRC}/marcher/*.cpp ${SRC}/cuda/*.cu ${SRC}/cuda/*.h ${SRC}/cuda/*.cpp
     ${SRC}/reference/*.h ${SRC}/reference/*.cpp ${SRC}/scenes/*.h ${SRC}/scenes/*.cpp
     ${SRC}/image/*.h ${SRC}/image/*.cpp ${SRC}/render/*.h ${SRC}/render/*.cpp
     ${SRC}/experiments/*.h ${SRC}/experiments/*.cpp ${SRC}/tests/*.h ${SRC}/tests/*.cpp)
execute_process(COMMAND ${CLANG_FORMAT} --dry-run --Werror ${sources}
                WORKING_DIRECTORY ${SRC} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "clang-format: sources above need formatting (run clang-format -i)")
endif()
