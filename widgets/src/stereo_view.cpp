#include "reachlab/widgets/stereo_view.h"

#include <QVTKOpenGLNativeWidget.h>
#include <vtkActor.h>
#include <vtkBillboardTextActor3D.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageActor.h>
#include <vtkImageData.h>
#include <vtkImageMapper3D.h>
#include <vtkInteractorStyleUser.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>

#include <QEvent>
#include <QMouseEvent>
#include <QVBoxLayout>
#include <cmath>

#include "image_conversion.h"
#include "vtk_embedding.h"

namespace reachlab::widgets {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kLabelPool = 12;

// Line geometry in VTK world coordinates of the image plane (x = column, y = flipped row).
struct LineLayer {
  vtkNew<vtkPolyData> data;
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> lines;
  vtkNew<vtkUnsignedCharArray> colours;
  vtkNew<vtkPolyDataMapper> mapper;
  vtkNew<vtkActor> actor;

  LineLayer(double z, float width) : m_z(z) {
    colours->SetNumberOfComponents(3);
    data->SetPoints(points);
    data->SetLines(lines);
    data->GetCellData()->SetScalars(colours);
    mapper->SetInputData(data);
    mapper->SetScalarModeToUseCellData();
    actor->SetMapper(mapper);
    actor->GetProperty()->SetLineWidth(width);
    actor->GetProperty()->SetLighting(false);
  }
  void reset() {
    points->Reset();
    lines->Reset();
    colours->Reset();
  }
  // image pixel (u right, v down) → world, with the one flip the image itself gets.
  vtkIdType add(const cv::Point2d& p, int height) {
    return points->InsertNextPoint(p.x, (height - 1) - p.y, m_z);
  }
  void segment(const cv::Point2d& a, const cv::Point2d& b, Rgb c, int height) {
    const vtkIdType ids[2] = {add(a, height), add(b, height)};
    lines->InsertNextCell(2, ids);
    colours->InsertNextTuple3(c.r, c.g, c.b);
  }
  void polyline(const std::vector<cv::Point2d>& pts, bool closed, Rgb c, int height) {
    for (std::size_t i = 0; i + 1 < pts.size(); ++i) segment(pts[i], pts[i + 1], c, height);
    if (closed && pts.size() > 2) segment(pts.back(), pts.front(), c, height);
  }
  void marker(const ImageOverlay::Marker& m, int height) {
    const double r = m.radius_px;
    const cv::Point2d p = m.p_px;
    switch (m.shape) {
      case MarkerShape::Cross:
        segment({p.x - r, p.y}, {p.x + r, p.y}, m.colour, height);
        segment({p.x, p.y - r}, {p.x, p.y + r}, m.colour, height);
        break;
      case MarkerShape::Square:
        polyline({{p.x - r, p.y - r}, {p.x + r, p.y - r}, {p.x + r, p.y + r}, {p.x - r, p.y + r}}, true,
                 m.colour, height);
        break;
      case MarkerShape::Diamond:
        polyline({{p.x, p.y - r}, {p.x + r, p.y}, {p.x, p.y + r}, {p.x - r, p.y}}, true, m.colour, height);
        break;
      case MarkerShape::Triangle: {  // apex up (the elbow cue)
        const cv::Point2d top(p.x, p.y - r), left(p.x - 0.87 * r, p.y + 0.5 * r),
            right(p.x + 0.87 * r, p.y + 0.5 * r);
        segment(top, right, m.colour, height);
        segment(right, left, m.colour, height);
        segment(left, top, m.colour, height);
        break;
      }
      case MarkerShape::Circle: {
        constexpr int kSides = 20;
        cv::Point2d prev(p.x + r, p.y);
        for (int i = 1; i <= kSides; ++i) {
          const double a = 2.0 * kPi * i / kSides;
          const cv::Point2d next(p.x + r * std::cos(a), p.y + r * std::sin(a));
          segment(prev, next, m.colour, height);
          prev = next;
        }
        break;
      }
    }
  }
  void commit() {
    points->Modified();
    lines->Modified();
    colours->Modified();
    data->Modified();
  }

 private:
  double m_z;
};

}  // namespace

struct StereoView::Impl {
  QVTKOpenGLNativeWidget* vtk_widget = nullptr;
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkImageData> image;
  vtkNew<vtkImageActor> image_actor;
  LineLayer overlay{1.0, 2.0f};
  LineLayer epipolar{2.0, 1.5f};
  std::vector<vtkSmartPointer<vtkBillboardTextActor3D>> labels;
  vtkNew<vtkTextActor> title;
  QString title_text;
  int visible_labels = 0;
  std::vector<ImageOverlay::Label> placed_labels;  // the overlay's, moved apart (kept: no allocation)
  int epipolar_points = 0;
  int width = 1, height = 1;
  bool cursor_visible = false;
  cv::Point2d cursor_px;
  std::vector<cv::Point2d> epipolar_curve;

  void fitCamera() {
    const int* size = window->GetSize();
    const double aspect = size[1] > 0 ? static_cast<double>(size[0]) / size[1] : 1.0;
    vtkCamera* camera = renderer->GetActiveCamera();
    const double cx = (width - 1) / 2.0, cy = (height - 1) / 2.0;
    camera->ParallelProjectionOn();
    camera->SetFocalPoint(cx, cy, 0.0);
    camera->SetPosition(cx, cy, 1000.0);
    camera->SetViewUp(0.0, 1.0, 0.0);
    // Whole image visible, centred, with a small margin.
    const double half_h = height / 2.0, half_w = width / 2.0;
    camera->SetParallelScale(1.02 * std::max(half_h, half_w / std::max(aspect, 1e-6)));
    renderer->ResetCameraClippingRange(0, width, 0, height, -10, 10);
  }

  // How many image pixels one pixel of the render window covers, as fitCamera() frames the
  // image (also before the first render has fitted the camera).
  double imagePixelsPerScreenPixel() {
    const int* size = window->GetSize();
    if (size[0] <= 1 || size[1] <= 1) return 1.0;
    const double aspect = static_cast<double>(size[0]) / size[1];
    return 2.0 * 1.02 * std::max(height / 2.0, width / 2.0 / aspect) / size[1];
  }

  void rebuildEpipolar() {
    epipolar.reset();
    epipolar.polyline(epipolar_curve, false, colours::kEpipolar, height);
    if (cursor_visible) {
      const double r = 10.0;
      epipolar.segment({cursor_px.x - r, cursor_px.y}, {cursor_px.x + r, cursor_px.y}, colours::kEpipolar,
                       height);
      epipolar.segment({cursor_px.x, cursor_px.y - r}, {cursor_px.x, cursor_px.y + r}, colours::kEpipolar,
                       height);
    }
    epipolar.commit();
    epipolar_points = static_cast<int>(epipolar_curve.size());
  }
};

StereoView::StereoView(const QString& title, QWidget* parent)
    : QWidget(parent), m_impl(std::make_unique<Impl>()) {
  Impl& d = *m_impl;
  d.vtk_widget = embedRenderWindow(*this, d.window, QSize(200, 150));
  d.vtk_widget->setMouseTracking(true);
  d.vtk_widget->installEventFilter(this);

  d.window->AddRenderer(d.renderer);
  d.renderer->SetBackground(colours::kBackground.rf(), colours::kBackground.gf(), colours::kBackground.bf());
  // A static, fitted image: no rotation or window/level from stray drags.
  vtkNew<vtkInteractorStyleUser> style;
  d.window->GetInteractor()->SetInteractorStyle(style);

  copyToVtkImage(cv::Mat(), *d.image);
  d.image_actor->GetMapper()->SetInputData(d.image);
  d.image_actor->InterpolateOff();
  d.renderer->AddActor(d.image_actor);
  d.renderer->AddActor(d.overlay.actor);
  d.renderer->AddActor(d.epipolar.actor);
  d.epipolar.actor->GetProperty()->SetOpacity(0.85);
  for (int i = 0; i < kLabelPool; ++i) {
    auto label = vtkSmartPointer<vtkBillboardTextActor3D>::New();
    label->GetTextProperty()->SetFontSize(15);
    label->GetTextProperty()->BoldOn();
    label->GetTextProperty()->SetShadow(true);
    label->SetVisibility(false);
    d.renderer->AddActor(label);
    d.labels.push_back(label);
  }
  d.title->SetInput(title.toUtf8().constData());
  d.title->GetTextProperty()->SetFontSize(14);
  d.title->GetTextProperty()->SetColor(0.8, 0.85, 0.92);
  d.title->SetPosition(8, 8);
  d.renderer->AddViewProp(d.title);
  d.title_text = title;
}

StereoView::~StereoView() = default;

void StereoView::setImage(const cv::Mat& image) {
  Impl& d = *m_impl;
  copyToVtkImage(image, *d.image);
  int dims[3];
  d.image->GetDimensions(dims);
  d.width = dims[0];
  d.height = dims[1];
}

void StereoView::setOverlay(const ImageOverlay& overlay) {
  Impl& d = *m_impl;
  d.overlay.reset();
  for (const auto& line : overlay.polylines)
    d.overlay.polyline(line.points_px, line.closed, line.colour, d.height);
  for (const auto& marker : overlay.markers) d.overlay.marker(marker, d.height);
  d.overlay.commit();
  // Apart in screen space: the labels' font has a fixed size on screen (15 px bold, about 9 px a
  // character), so in image pixels they are larger the smaller the view shows the image.
  d.placed_labels.assign(overlay.labels.begin(), overlay.labels.end());
  const double image_px_per_screen_px = d.imagePixelsPerScreenPixel();
  separateLabels(d.placed_labels, 9.0 * image_px_per_screen_px, 18.0 * image_px_per_screen_px);
  d.visible_labels = 0;
  for (const auto& label : d.placed_labels) {
    if (d.visible_labels >= kLabelPool) break;
    vtkBillboardTextActor3D* actor = d.labels[d.visible_labels++];
    actor->SetInput(label.text.c_str());
    actor->SetPosition(label.p_px.x, (d.height - 1) - label.p_px.y, 3.0);
    actor->GetTextProperty()->SetColor(label.colour.rf(), label.colour.gf(), label.colour.bf());
    actor->SetVisibility(true);
  }
  for (int i = d.visible_labels; i < kLabelPool; ++i) d.labels[i]->SetVisibility(false);
}

void StereoView::setEpipolarCurve(const std::vector<cv::Point2d>& curve_px) {
  m_impl->epipolar_curve = curve_px;
  m_impl->rebuildEpipolar();
}

void StereoView::setCursorMarker(bool visible, const cv::Point2d& p_px) {
  m_impl->cursor_visible = visible;
  m_impl->cursor_px = p_px;
  m_impl->rebuildEpipolar();
}

void StereoView::setCaption(const QString& text) {
  const QString full = text.isEmpty() ? m_impl->title_text : m_impl->title_text + "  ·  " + text;
  m_impl->title->SetInput(full.toUtf8().constData());
}

void StereoView::render() {
  m_impl->fitCamera();
  m_impl->window->Render();
}

cv::Size StereoView::imageSize() const {
  return {m_impl->width, m_impl->height};
}
int StereoView::overlayLineCount() const {
  return static_cast<int>(m_impl->overlay.lines->GetNumberOfCells());
}
int StereoView::labelCount() const {
  return m_impl->visible_labels;
}
int StereoView::epipolarPointCount() const {
  return m_impl->epipolar_points;
}

bool StereoView::imagePixelAt(const QPoint& widget_pos, cv::Point2d& px) const {
  Impl& d = *m_impl;
  const double ratio = d.vtk_widget->devicePixelRatioF();
  const double x = widget_pos.x() * ratio;
  const double y = (d.vtk_widget->height() - widget_pos.y() - 1) * ratio;
  d.renderer->SetDisplayPoint(x, y, 0.0);
  d.renderer->DisplayToWorld();
  double world[4];
  d.renderer->GetWorldPoint(world);
  if (std::abs(world[3]) > 1e-12)
    for (int i = 0; i < 3; ++i) world[i] /= world[3];
  px = {world[0], (d.height - 1) - world[1]};
  return px.x >= -0.5 && px.y >= -0.5 && px.x <= d.width - 0.5 && px.y <= d.height - 0.5;
}

bool StereoView::eventFilter(QObject* watched, QEvent* event) {
  if (watched == m_impl->vtk_widget) {
    if (event->type() == QEvent::MouseMove) {
      cv::Point2d px;
      if (imagePixelAt(static_cast<QMouseEvent*>(event)->pos(), px))
        emit cursorMoved(px.x, px.y);
      else
        emit cursorLeft();
    } else if (event->type() == QEvent::Leave) {
      emit cursorLeft();
    }
  }
  return QWidget::eventFilter(watched, event);
}

}  // namespace reachlab::widgets
