# Golden tests: each scene that declares GOLDEN = dict(steps=..., dt=...) runs through the host app
# and is compared with tests/golden/data/<scene>.json. The state hash is compared exactly in the
# release preset (RelWithDebInfo, -ffp-contract=off); elsewhere the sampled centres of mass are
# compared with a tolerance. Regenerate: CHOREO_UPDATE_GOLDEN=1 ctest --preset golden
set(exact OFF)
if(CMAKE_BUILD_TYPE STREQUAL "RelWithDebInfo" AND CHOREO_DETERMINISTIC_FP AND NOT CHOREO_SANITIZE)
  set(exact ON)
endif()
foreach(scene showcase)
  add_test(NAME golden.${scene}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_golden.py
            --choreo $<TARGET_FILE:choreo_app>
            --scene ${PROJECT_SOURCE_DIR}/scenes/${scene}.py
            --data ${CMAKE_CURRENT_SOURCE_DIR}/data/${scene}.json
            --exact ${exact})
  set_tests_properties(golden.${scene} PROPERTIES LABELS golden TIMEOUT 600)
endforeach()

# the renderer's golden image
if(TARGET choreo_render_embree)
  add_test(NAME golden.image.render_reference
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_image.py
            --choreo $<TARGET_FILE:choreo_app>
            --scene ${PROJECT_SOURCE_DIR}/scenes/render_reference.py
            --image ${CMAKE_CURRENT_SOURCE_DIR}/images/render_reference.png)
  set_tests_properties(golden.image.render_reference PROPERTIES LABELS golden TIMEOUT 300)
else()
  choreo_skipped_test(golden.image.render_reference
    "the render_embree plugin was not built (CHOREO_WITH_EMBREE is OFF)" golden)
endif()
