#include "tracking/colour_model.h"

namespace octoarm::tracking {

ColourModels FitColourModels(const ColourHistogram& arm, const cv::Mat& image, const cv::Mat& skip) {
  const int channels = image.channels();
  ColourHistogram background(channels);
  CV_Assert(background.bins() == arm.bins());
  for (int y = 0; y < image.rows; ++y) {
    const std::uint8_t* v = image.ptr<std::uint8_t>(y);
    const std::uint8_t* k = skip.ptr<std::uint8_t>(y);
    for (int x = 0; x < image.cols; ++x) {
      if (!k[x]) background.Add(v + x * channels);
    }
  }
  ColourModels models{arm, std::vector<char>(arm.bins())};
  for (std::size_t bin = 0; bin < arm.bins(); ++bin)
    models.armlike[bin] = arm.Frequency(bin) > background.Frequency(bin);
  return models;
}

cv::Mat ArmlikePixels(const ColourModels& models, const cv::Mat& image) {
  const int channels = image.channels();
  cv::Mat armlike(image.size(), CV_8U);
  for (int y = 0; y < image.rows; ++y) {
    const std::uint8_t* v = image.ptr<std::uint8_t>(y);
    std::uint8_t* a = armlike.ptr<std::uint8_t>(y);
    for (int x = 0; x < image.cols; ++x) a[x] = models.Armlike(v + x * channels) ? 255 : 0;
  }
  return armlike;
}

}  // namespace octoarm::tracking
