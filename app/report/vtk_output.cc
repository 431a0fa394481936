#include "vtk_output.h"

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkRenderWindow.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>

#include "robocal/file_io.h"

namespace robocal::report {

Status WriteWindowPng(vtkRenderWindow* window, const std::string& path) {
  // No multisampling: with Mesa's software rasteriser (llvmpipe, what Xvfb
  // gives) VTK's default of 8 samples doubled the CPU time of a report
  // (3.1 s -> 1.5 s user for the default scenario) for slightly smoother lines.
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
