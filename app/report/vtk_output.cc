#include "vtk_output.h"

#include <filesystem>
#include <system_error>

#include <unistd.h>

#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkRenderWindow.h>
#include <vtkWindowToImageFilter.h>

namespace robocal::report {

Status WriteWindowPng(vtkRenderWindow* window, const std::string& path) {
  window->Render();
  vtkNew<vtkWindowToImageFilter> capture;
  capture->SetInput(window);
  capture->SetInputBufferTypeToRGB();
  capture->ReadFrontBufferOff();
  capture->Update();

  const std::string temporary = path + ".tmp." + std::to_string(::getpid()) + ".png";
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(temporary.c_str());
  writer->SetInputConnection(capture->GetOutputPort());
  writer->Write();
  std::error_code ec;
  if (writer->GetErrorCode() != 0 || !std::filesystem::is_regular_file(temporary, ec)) {
    std::filesystem::remove(temporary, ec);
    return Status::Error(path + ": cannot write PNG");
  }
  std::filesystem::rename(temporary, path, ec);
  if (ec) {
    std::filesystem::remove(temporary, ec);
    return Status::Error(path + ": cannot write: " + ec.message());
  }
  return Status::Ok();
}

}  // namespace robocal::report
