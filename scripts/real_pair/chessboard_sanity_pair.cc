// Sanity pair without ground truth (docs/primitives_stereo.md §Real pair: error analysis): calibrate
// opencv-doc's chessboard stereo rig (left/rightNN.jpg, 9x6 corners, as OpenCV's stereo_calib sample),
// rectify pair NN (default 01) and write, in the current directory, rect_leftNN.png / rect_rightNN.png,
// rect_calib.yaml (the testbed's calibration format for the rectified images, R = I; the baseline
// assumes 25 mm squares, which disparities do not depend on) and rect_sgbmNN.png, SGBM's disparity
// rounded to whole px (0 = invalid) as pseudo truth: scores against it measure agreement with SGBM.
// Not part of the build:
//   g++ -O2 -std=c++17 scripts/real_pair/chessboard_sanity_pair.cc -o /tmp/sanity $(pkg-config --cflags --libs opencv4)
//   (cd /tmp && ./sanity 01)
//   build/bin/testbed perception-report --real /tmp/rect_left01.png /tmp/rect_right01.png \
//       --calib /tmp/rect_calib.yaml --gt-disparity /tmp/rect_sgbm01.png --gt-scale 1 --runs 1 --out /tmp/sanity_out
#include <cstdio>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
int main(int argc, char** argv) {
  const std::string D = "/usr/share/doc/opencv-doc/examples/data/";
  const int ids[] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 12, 13, 14};
  const cv::Size bs(9, 6);
  std::vector<std::vector<cv::Point3f>> obj;
  std::vector<std::vector<cv::Point2f>> pl, pr;
  cv::Size sz;
  for (int id : ids) {
    char a[16];
    snprintf(a, sizeof a, "%02d.jpg", id);
    cv::Mat l = cv::imread(D + "left" + a, 0), r = cv::imread(D + "right" + a, 0);
    sz = l.size();
    std::vector<cv::Point2f> cl, cr;
    if (!cv::findChessboardCorners(l, bs, cl) || !cv::findChessboardCorners(r, bs, cr)) continue;
    const cv::TermCriteria tc(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 30, 0.01);
    cv::cornerSubPix(l, cl, {11, 11}, {-1, -1}, tc);
    cv::cornerSubPix(r, cr, {11, 11}, {-1, -1}, tc);
    std::vector<cv::Point3f> o;
    for (int y = 0; y < bs.height; ++y)
      for (int x = 0; x < bs.width; ++x) o.emplace_back(x, y, 0);
    obj.push_back(o);
    pl.push_back(cl);
    pr.push_back(cr);
  }
  cv::Mat K1 = cv::initCameraMatrix2D(obj, pl, sz, 0), K2 = cv::initCameraMatrix2D(obj, pr, sz, 0), D1, D2, R, T, E, F;
  const double rms =
      cv::stereoCalibrate(obj, pl, pr, K1, D1, K2, D2, sz, R, T, E, F,
                          cv::CALIB_FIX_ASPECT_RATIO | cv::CALIB_ZERO_TANGENT_DIST | cv::CALIB_USE_INTRINSIC_GUESS |
                              cv::CALIB_SAME_FOCAL_LENGTH | cv::CALIB_RATIONAL_MODEL | cv::CALIB_FIX_K3 |
                              cv::CALIB_FIX_K4 | cv::CALIB_FIX_K5);
  cv::Mat R1, R2, P1, P2, Q;
  cv::stereoRectify(K1, D1, K2, D2, sz, R, T, R1, R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY, 0);
  printf("pairs %zu rms %.3f  P1 f %.1f  P2[0,3] %.2f\n", obj.size(), rms, P1.at<double>(0, 0), P2.at<double>(0, 3));
  cv::Mat m1l, m2l, m1r, m2r;
  cv::initUndistortRectifyMap(K1, D1, R1, P1, sz, CV_16SC2, m1l, m2l);
  cv::initUndistortRectifyMap(K2, D2, R2, P2, sz, CV_16SC2, m1r, m2r);
  const std::string id = argc > 1 ? argv[1] : "01";
  cv::Mat l = cv::imread(D + "left" + id + ".jpg"), r = cv::imread(D + "right" + id + ".jpg"), lr, rr;
  cv::remap(l, lr, m1l, m2l, cv::INTER_LINEAR);
  cv::remap(r, rr, m1r, m2r, cv::INTER_LINEAR);
  cv::imwrite("rect_left" + id + ".png", lr);
  cv::imwrite("rect_right" + id + ".png", rr);
  const int nd = 64, b = 5, b2 = b * b;
  cv::Ptr<cv::StereoSGBM> s = cv::StereoSGBM::create(0, nd, b, 8 * 3 * b2, 32 * 3 * b2, 1, 0, 10, 100, 2);
  cv::Mat d;
  s->compute(lr, rr, d);
  cv::Mat g(d.size(), CV_8U, cv::Scalar(0));
  int valid = 0;
  for (int y = 0; y < d.rows; ++y)
    for (int x = 0; x < d.cols; ++x) {
      const short v = d.at<short>(y, x);
      if (v > 0) {
        g.at<uchar>(y, x) = cv::saturate_cast<uchar>(v / 16.0 + 0.5);
        ++valid;
      }
    }
  cv::imwrite("rect_sgbm" + id + ".png", g);
  printf("SGBM valid %.1f%%\n", 100.0 * valid / d.total());
  const double f = P1.at<double>(0, 0), cx = P1.at<double>(0, 2), cy = P1.at<double>(1, 2);
  const double B = -P2.at<double>(0, 3) / P2.at<double>(0, 0) * 0.025;  // 25 mm squares (assumed)
  std::ofstream y("rect_calib.yaml");
  auto mat = [&](const char* n, int rows, int cols, std::vector<double> v) {
    y << n << ": !!opencv-matrix\n   rows: " << rows << "\n   cols: " << cols << "\n   dt: d\n   data: [ ";
    for (size_t i = 0; i < v.size(); ++i) y << v[i] << (i + 1 < v.size() ? ", " : " ]\n");
  };
  y << "%YAML:1.0\n---\nimage_width: " << sz.width << "\nimage_height: " << sz.height << "\n";
  mat("K1", 3, 3, {f, 0, cx, 0, f, cy, 0, 0, 1});
  mat("D1", 1, 5, {0, 0, 0, 0, 0});
  mat("K2", 3, 3, {f, 0, cx, 0, f, cy, 0, 0, 1});
  mat("D2", 1, 5, {0, 0, 0, 0, 0});
  mat("R", 3, 3, {1, 0, 0, 0, 1, 0, 0, 0, 1});
  mat("T", 3, 1, {-B, 0, 0});
  mat("R1", 3, 3, {1, 0, 0, 0, 1, 0, 0, 0, 1});
  mat("R2", 3, 3, {1, 0, 0, 0, 1, 0, 0, 0, 1});
  mat("P1", 3, 4, {f, 0, cx, 0, 0, f, cy, 0, 0, 0, 1, 0});
  mat("P2", 3, 4, {f, 0, cx, -f * B, 0, f, cy, 0, 0, 0, 1, 0});
  mat("Q", 4, 4, {1, 0, 0, -cx, 0, 1, 0, -cy, 0, 0, 0, f, 0, 0, 1 / B, 0});
}
