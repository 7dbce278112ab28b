#pragma once
// The vision stage's failure, alone: what an exit-code table needs, without OpenCV.
#include <string>

namespace scara::compiler {

//! Why the vision stage produced nothing.
struct VisionFailure {
  enum class Kind {
    kBadImage,        //!< empty image or unsupported type
    kBadOptions,      //!< an option is out of range
    kEmptyMask,       //!< the threshold selected no pixel
    kFullMask,        //!< the threshold selected (nearly) the whole image
    kNoObject,        //!< nothing left above the minimum area / away from the border
    kBorderObject,    //!< an object touches the border and the policy is kFail
    kOutlineFailed,   //!< an outline could not be made (e.g. too few Harris corners)
    kBadMapping,      //!< a pixel maps behind the homography's horizon
  };
  Kind kind = Kind::kNoObject;
  std::string message;  //!< says what and where, e.g. "object 2 touches the image border"
  int object = -1;      //!< the object concerned, numbered from 1 in found order, or -1

  //! One line for people: what failed and where, e.g. "object 2 (31.0 mm², bounding box at x
  //! 0..40 px, y 12..60 px) touches the image border" (the message names the object).
  std::string describe() const;
};

}  // namespace scara::compiler
