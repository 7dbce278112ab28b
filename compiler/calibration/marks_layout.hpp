#pragma once
// The calibration marks: a grid of crosses the arm draws at known joint positions, and how a
// marks program's header lists them (JPROG option lines marks.* and mark.I.J, formats/JPROG.md).
//
// A mark is a cross whose +x arm is mark_mm long, its +y arm 3/4 of that and its -x and -y arms
// half, so that a photo shows the robot's +x and +y directions (x: the longer bar, the sign:
// the longer side) without assuming how the camera is turned or mirrored.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "geometry/polygon.hpp"
#include "base/expected.hpp"
#include "robot/joints.hpp"

namespace scara::compiler {

inline constexpr double kYArmShare = 0.75;     //!< +y arm / mark_mm
inline constexpr double kShortArmShare = 0.5;  //!< -x and -y arms / mark_mm

struct MarkGrid {
  int count_x = 5;              //!< marks along robot x
  int count_y = 4;              //!< marks along robot y
  double pitch_mm = 25;         //!< distance between neighbouring marks, mm
  geometry::PointMm centre_mm{60, 165};  //!< centre of the grid, robot mm
  double mark_mm = 12;          //!< length of the +x arm, mm (see kYArmShare, kShortArmShare)
  //! Marks drawn with both elbows and two tool orientations (mark_elbow, mark_turns_wrist), so
  //! that a photo tells the arm's geometry from the camera's mapping (scara-calib --fit-arm).
  bool both_elbows = false;
};

//! One mark: its place in the grid and where it is.
struct Mark {
  int i = 0;                    //!< index along x, 0 at the smallest x
  int j = 0;                    //!< index along y
  geometry::PointMm nominal_mm;   //!< the grid point
  geometry::PointMm commanded_mm; //!< the crossing of the arms as FK of the ticks written
  bool drawn = true;              //!< false: out of the arm's reach, left out of the program
  //! With both_elbows: the elbow branch and the tool orientation phi the mark was drawn with.
  robot::Elbow elbow = robot::Elbow::positive;
  std::optional<double> phi_rad;
};

//! A mark left out of a grid's drawing, and why.
struct LeftOutMark {
  std::size_t index = 0;  //!< into grid_marks(grid)
  std::string why;        //!< "mark I,J (X, Y) mm: ..."
};

//! The grid and its marks, as a marks program's header holds them.
struct MarkSet {
  MarkGrid grid;
  std::vector<Mark> marks;  //!< by j, then i
};

//! "2,3": how messages and reports name a mark.
std::string mark_name(int i, int j);

//! The grid points, by j then i (commanded_mm = nominal_mm).
std::vector<Mark> grid_marks(const MarkGrid& grid);

//! Drawing order: serpentine (rows of constant j, alternately by increasing and decreasing i);
//! indices into grid_marks().
std::vector<std::size_t> serpentine_order(const MarkGrid& grid);

//! With both elbows, mark i,j is drawn with the positive elbow when i + j is even (a checkerboard:
//! two crosses drawn on one place could not be told apart in a photo) ...
robot::Elbow mark_elbow(int i, int j);
//! ... and, on odd rows, with phi turned from the orientation the planner would choose.
bool mark_turns_wrist(int i, int j);

//! Drawing order with both elbows: the positive elbow's marks in serpentine order, then the
//! negative's (one elbow change); indices into grid_marks().
std::vector<std::size_t> both_elbows_order(const MarkGrid& grid);

//! The cross at a mark as one closed ring, starting at the tip of the +x arm and passing through
//! the centre between the arms: +x tip, C, +y tip, C, -x tip, C, -y tip, C (each arm out and back).
std::vector<geometry::PointMm> cross_ring(const MarkGrid& grid, geometry::PointMm centre_mm);

//! Checks the grid's numbers (counts >= 2, finite positive sizes, arms shorter than the pitch).
std::optional<std::string> grid_problem(const MarkGrid& grid);

//! The header option lines (key, value) of a mark set: marks.grid, marks.pitch_mm,
//! marks.centre_mm, marks.mark_mm, marks.elbows "both" (only with both elbows), marks.not_drawn
//! "I,J I,J ..." (only when some are not), then mark.I.J X_MM,Y_MM (commanded) per drawn mark by
//! j then i, and with both elbows mark_pose.I.J pos|neg,PHI_DEG per drawn mark.
std::vector<std::pair<std::string, std::string>> mark_options(const MarkSet& set);

//! Reads a mark set back from a program's option lines (other options are ignored). Fails on a
//! missing or malformed marks.* line, a drawn mark's line missing or malformed, extra mark lines.
Expected<MarkSet, std::string> marks_from_options(const std::vector<std::pair<std::string, std::string>>& options);

}  // namespace scara::compiler
