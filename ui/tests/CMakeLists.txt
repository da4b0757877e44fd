# The studio's tests: GoogleTest with a QApplication, under Xvfb (Qt's offscreen
# platform cannot host a QOpenGLWidget). ctest starts them through xvfb-run when it is
# installed; without it (and without a display) they exit 77, which ctest reports as
# skipped.
find_package(GTest REQUIRED)
find_package(Qt6 REQUIRED COMPONENTS Test)
find_program(XVFB_RUN xvfb-run)
file(GLOB ui_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_ui_*.cpp)
foreach(src ${ui_test_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src} studio_test_main.cpp)
  target_link_libraries(${name} PRIVATE tomato_studio_lib Qt6::Test GTest::gtest)
  target_compile_definitions(${name} PRIVATE TOMATO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(XVFB_RUN)
    add_test(NAME ${name} COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x1024x24"
                                  $<TARGET_FILE:${name}>)
  else()
    add_test(NAME ${name} COMMAND ${name})
  endif()
  set_tests_properties(${name} PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77
                       ENVIRONMENT "QT_QPA_PLATFORM=xcb")
endforeach()
