// ITK-side helpers shared by the ITK translation units of image_io: messages, and keeping ITK quiet.
#pragma once

#include <iostream>
#include <mutex>
#include <sstream>
#include <string>

#include <itkMacro.h>
#include <itkObject.h>

namespace anatomesh::image_io_detail {

// ITK's descriptions start "ITK ERROR: Class(0x...): "; the class and address mean nothing to a user.
inline std::string itk_message(const itk::ExceptionObject& exception) {
  std::string text = exception.GetDescription();
  if (text.rfind("ITK ERROR:", 0) == 0) {
    const std::size_t end = text.find("): ");
    if (end != std::string::npos) text.erase(0, end + 3);
  }
  return text;
}

// Libraries never print, but ITK's MetaIO and GDCM write to std::cerr directly, and MetaIO
// reports a short data file only that way ("data not read completely") while the read
// "succeeds". For the duration of one image_io call this object switches ITK's own warnings
// off, sends std::cerr into a string the caller can inspect, and serialises image_io calls
// (the stream swap is process-wide).
class QuietItk {
 public:
  QuietItk() : lock_(mutex()), previous_(std::cerr.rdbuf(captured_.rdbuf())) {
    itk::Object::GlobalWarningDisplayOff();
  }
  ~QuietItk() { std::cerr.rdbuf(previous_); }
  QuietItk(const QuietItk&) = delete;
  QuietItk& operator=(const QuietItk&) = delete;

  std::string text() const { return captured_.str(); }

 private:
  static std::mutex& mutex() {
    static std::mutex instance;
    return instance;
  }
  std::lock_guard<std::mutex> lock_;
  std::ostringstream captured_;
  std::streambuf* previous_;
};

}  // namespace anatomesh::image_io_detail
