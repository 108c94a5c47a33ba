#include "common/opencv_threads.h"

#include <opencv2/core/utility.hpp>

namespace digihead {

void keepOpenCvOnCallingThread() { cv::setNumThreads(1); }

}  // namespace digihead
