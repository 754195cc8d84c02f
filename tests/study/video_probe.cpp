// Reads a video back with OpenCV (independent of how it was written): prints
// "frames F fps R width W height H decoded D" where D counts frames actually decoded.
#include <cstdio>
#include <opencv2/videoio.hpp>

int main(int argc, char** argv) {
  if (argc != 2) return std::fprintf(stderr, "usage: video_probe FILE.mp4\n"), 2;
  cv::VideoCapture cap(argv[1], cv::CAP_FFMPEG);
  if (!cap.isOpened()) return std::fprintf(stderr, "video_probe: cannot open %s\n", argv[1]), 1;
  const double frames = cap.get(cv::CAP_PROP_FRAME_COUNT), fps = cap.get(cv::CAP_PROP_FPS);
  const int w = static_cast<int>(cap.get(cv::CAP_PROP_FRAME_WIDTH)), h = static_cast<int>(cap.get(cv::CAP_PROP_FRAME_HEIGHT));
  cv::Mat f;
  int decoded = 0;
  while (cap.read(f)) ++decoded;
  std::printf("frames %.0f fps %.3f width %d height %d decoded %d\n", frames, fps, w, h, decoded);
  return 0;
}
