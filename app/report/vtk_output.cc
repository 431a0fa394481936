#include "vtk_output.h"

#include <stdexcept>

#include <vtkContextView.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkRendererCollection.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>

#include "robocal/file_io.h"

namespace robocal::report {
namespace {

// The window of the live FigureWindowScope (reports render on one thread).
vtkSmartPointer<vtkRenderWindow>& SharedWindow() {
  static vtkSmartPointer<vtkRenderWindow> window;
  return window;
}
// zlib level of the PNGs: VTK's default, 5 (PNG encoding is about 14 % of a
// report's CPU time, docs/report.md "Determinism and speed").
constexpr int kPngCompressionLevel = 5;

bool& ScopeAlive() {
  static bool alive = false;
  return alive;
}

vtkSmartPointer<vtkRenderWindow> NewWindow() {
  auto window = vtkSmartPointer<vtkRenderWindow>::New();
  window->SetOffScreenRendering(1);
  // No multisampling: with Mesa's software rasteriser (llvmpipe, what Xvfb
  // gives) VTK's default of 8 samples doubled the CPU time of a report
  // (3.1 s -> 1.5 s user for the default scenario) for slightly smoother lines.
  window->SetMultiSamples(0);
  return window;
}

void RemoveRenderers(vtkRenderWindow* window) {
  while (vtkRenderer* renderer = window->GetRenderers()->GetFirstRenderer()) {
    window->RemoveRenderer(renderer);
  }
}

}  // namespace

FigureWindowScope::FigureWindowScope() {
  if (ScopeAlive()) throw std::logic_error("FigureWindowScope: a scope is already alive");
  ScopeAlive() = true;
}

FigureWindowScope::~FigureWindowScope() {
  if (SharedWindow()) {
    RemoveRenderers(SharedWindow());
    SharedWindow()->Finalize();
    SharedWindow() = nullptr;
  }
  ScopeAlive() = false;
}

vtkSmartPointer<vtkRenderWindow> FigureWindow(int width, int height) {
  if (!ScopeAlive()) {
    vtkSmartPointer<vtkRenderWindow> window = NewWindow();
    window->SetSize(width, height);
    return window;
  }
  if (!SharedWindow()) SharedWindow() = NewWindow();
  RemoveRenderers(SharedWindow());
  SharedWindow()->SetSize(width, height);
  return SharedWindow();
}

void UseFigureWindow(vtkContextView* view, int width, int height) {
  view->SetRenderWindow(FigureWindow(width, height));
  view->GetRenderer()->SetBackground(1.0, 1.0, 1.0);
}

Status WriteWindowPng(vtkRenderWindow* window, const std::string& path) {
  window->SetMultiSamples(0);
  window->Render();
  vtkNew<vtkWindowToImageFilter> capture;
  capture->SetInput(window);
  capture->SetInputBufferTypeToRGB();
  capture->ReadFrontBufferOff();
  capture->Update();

  return WriteFileAtomically(path, [&capture](std::string* bytes) {
    vtkNew<vtkPNGWriter> writer;
    writer->WriteToMemoryOn();
    writer->SetCompressionLevel(kPngCompressionLevel);
    writer->SetInputConnection(capture->GetOutputPort());
    writer->Write();
    vtkUnsignedCharArray* png = writer->GetResult();
    if (writer->GetErrorCode() != 0 || png == nullptr || png->GetNumberOfValues() == 0) {
      return Status::Error("cannot write PNG");
    }
    const auto* data = png->GetPointer(0);
    bytes->assign(reinterpret_cast<const char*>(data),
                  static_cast<size_t>(png->GetNumberOfValues()));
    return Status::Ok();
  });
}

}  // namespace robocal::report
