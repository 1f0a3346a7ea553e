// GoogleTest main for GUI tests: the OpenGL surface format must be set before QApplication
// exists, and the tests need a QApplication (run them under xvfb-run without a display).
#include <gtest/gtest.h>

#include <QVTKOpenGLNativeWidget.h>
#include <QApplication>
#include <QSurfaceFormat>
#include <cstdio>
#include <cstring>

int main(int argc, char** argv) {
  // Test discovery only lists names: it must work without a display.
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--gtest_list_tests") == 0) {
      ::testing::InitGoogleTest(&argc, argv);
      return RUN_ALL_TESTS();
    }
#ifdef REACHLAB_GUI_TESTS_DISABLED
  // Skipped, not passed: ctest reads exit code 77 as "skipped" (SKIP_RETURN_CODE), so a build
  // without GUI tests does not report them green. (A "-*" filter ran nothing and passed.)
  std::fprintf(stderr, "GUI tests are off in this build (REACHLAB_TESTS_GUI=OFF): skipped\n");
  return 77;
#endif
  ::testing::InitGoogleTest(&argc, argv);
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  return RUN_ALL_TESTS();
}
