# The scene fuzzer (libFuzzer, clang only) and its bounded run in the test suite. Built only
# in the sanitizer build with clang, where the sanitizers turn memory errors and undefined
# behaviour into reported crashes.
add_executable(scene_fuzzer scene_fuzzer.cpp)
# Coverage feedback from the code under test, not just the driver. The ASan runtime supplies
# the coverage callbacks for the other programs that link these libraries.
foreach(lib marchlab_scenes marchlab_marcher)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()
target_compile_options(scene_fuzzer PRIVATE -fsanitize=fuzzer)
target_link_options(scene_fuzzer PRIVATE -fsanitize=fuzzer)
target_link_libraries(scene_fuzzer PRIVATE marchlab_marcher marchlab_scenes)

# 60 s of fuzzing from the scene files and the bad-scene corpus as seeds. New inputs go to a
# scratch corpus in the build tree; a crash leaves its input as fuzz-crash-* there and fails
# the test (turn it into a tests/data/bad_scenes/ file, see README.md).
set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus)
add_test(NAME scene_fuzzer_corpus_dir
         COMMAND ${CMAKE_COMMAND} -E make_directory ${work})
add_test(NAME scene_fuzzer_bounded_run
         COMMAND scene_fuzzer -max_total_time=60 -timeout=10 -rss_limit_mb=4096
                 -dict=${CMAKE_CURRENT_SOURCE_DIR}/scene.dict
                 -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/fuzz-crash-
                 -print_final_stats=1
                 ${work} ${PROJECT_SOURCE_DIR}/scenes ${PROJECT_SOURCE_DIR}/tests/data/bad_scenes)
# Started first (COST): its minute then runs beside the rest of the suite.
set_tests_properties(scene_fuzzer_bounded_run PROPERTIES DEPENDS scene_fuzzer_corpus_dir TIMEOUT 300
                     COST 100)
set_tests_properties(scene_fuzzer_corpus_dir scene_fuzzer_bounded_run PROPERTIES LABELS fuzz)
