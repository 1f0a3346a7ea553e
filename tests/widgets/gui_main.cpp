// GoogleTest main for GUI tests: the OpenGL surface format must be set before QApplication
// exists, and the tests need a QApplication (run them under xvfb-run without a display).
#include <gtest/gtest.h>

#include <QVTKOpenGLNativeWidget.h>
#include <QApplication>
#include <QSurfaceFormat>
#include <cstring>

int main(int argc, char** argv) {
  // Test discovery only lists names: it must work without a display.
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--gtest_list_tests") == 0) {
      ::testing::InitGoogleTest(&argc, argv);
      return RUN_ALL_TESTS();
    }
  ::testing::InitGoogleTest(&argc, argv);
#ifdef REACHLAB_GUI_TESTS_DISABLED
  ::testing::GTEST_FLAG(filter) = "-*";
#endif
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  return RUN_ALL_TESTS();
}
