#include "study/run_video.hpp"

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

namespace study {

struct RunVideo::Impl {
  cv::VideoWriter writer;
};

RunVideo::RunVideo(std::string path, double fps) : impl_(std::make_unique<Impl>()), path_(std::move(path)), fps_(fps) {}
RunVideo::~RunVideo() { close(); }

void RunVideo::close() {
  if (impl_ && impl_->writer.isOpened()) impl_->writer.release();
}

ersa::Expected<bool> RunVideo::add(const cv::Mat& study, const cv::Mat& wrist) {
  const cv::Mat* frame = &study;
  if (!wrist.empty()) {
    const int w = static_cast<int>(std::lround(wrist.cols * static_cast<double>(study.rows) / wrist.rows));
    cv::resize(wrist, scaled_, cv::Size(w, study.rows), 0, 0, cv::INTER_AREA);
    canvas_.create(study.rows, study.cols + w, CV_8UC3);
    study.copyTo(canvas_(cv::Rect(0, 0, study.cols, study.rows)));
    scaled_.copyTo(canvas_(cv::Rect(study.cols, 0, w, study.rows)));
    frame = &canvas_;
  }
  if (!impl_->writer.isOpened()) {
    // Even sizes: most players and encoders need them.
    size_ = cv::Size(frame->cols & ~1, frame->rows & ~1);
    if (!impl_->writer.open(path_, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps_, size_, true))
      return ersa::make_error(path_ + ": cannot open a video writer (OpenCV without FFmpeg?)");
  }
  if (frame->cols != size_.width || frame->rows != size_.height)
    impl_->writer.write((*frame)(cv::Rect(0, 0, size_.width, size_.height)));
  else
    impl_->writer.write(*frame);
  ++frames_;
  return true;
}

}  // namespace study
