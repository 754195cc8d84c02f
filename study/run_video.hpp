// An MP4 of a run (ersa run --video): the study camera, optionally the wrist camera beside it,
// at a fixed rate of simulated time. OpenCV's VideoWriter (FFmpeg backend, MPEG-4 part 2).
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <string>

#include "ersa/expected.hpp"

namespace study {

class RunVideo {
 public:
  // Opens on the first frame (its size decides the video's). Errors name the file.
  RunVideo(std::string path, double fps);
  ~RunVideo();
  // `study` BGR; `wrist` BGR or empty. The wrist frame is scaled to the study frame's height and put on its right.
  ersa::Expected<bool> add(const cv::Mat& study, const cv::Mat& wrist = {});
  int frames() const { return frames_; }
  int width() const { return size_.width; }
  int height() const { return size_.height; }
  double fps() const { return fps_; }
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_;
  double fps_;
  int frames_ = 0;
  cv::Size size_;
  cv::Mat canvas_, scaled_;
};

}  // namespace study
