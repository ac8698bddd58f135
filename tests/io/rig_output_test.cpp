// Tethers beside the frames (rig_output.hpp): the OBJ polylines read back to the same points,
// and a malformed file is refused naming the line.
#include "balloon/io/rig_output.hpp"

#include <unistd.h>
#include <catch2/catch.hpp>
#include <fstream>
#include <string>

#include "balloon/errors.hpp"
#include "balloon/io/export.hpp"

using namespace balloon;

TEST_CASE("Tether polylines written as OBJ read back point for point", "[io][rig]") {
  Vertices a(3, 3), b(2, 3);
  a << 0, 0, 0, 0.1, 0.2, 0.3, 1e4, -2.5, 7.25;
  b << 1, 1, 1, 2, 2, 2;
  const std::string path = "/tmp/balloon_tethers_" + std::to_string(::getpid()) + ".obj";
  write_file_atomically(path, tethers_obj({a, b}, "test"));
  const std::vector<Vertices> back = read_tethers_obj(path);
  REQUIRE(back.size() == 2);
  CHECK(back[0].isApprox(a, 1e-9));
  CHECK(back[1] == b);
  CHECK(payload_columns(2) == ",payload0_x,payload0_y,payload0_z,payload1_x,payload1_y,payload1_z");
  std::string row;
  append_payload_values(row, {Eigen::Vector3d(1, 2, 3)});
  CHECK(row == ",1,2,3");
  {
    std::ofstream f(path);
    f << "v 0 0 0\nv 1 1 1\nl 1 3\n";
  }
  CHECK_THROWS_WITH(read_tethers_obj(path),
                    Catch::Contains("line 3") && Catch::Contains("point 3"));
  {
    std::ofstream f(path);
    f << "v 0 0\n";
  }
  CHECK_THROWS_WITH(read_tethers_obj(path), Catch::Contains("line 1"));
  std::remove(path.c_str());
  CHECK_THROWS_AS(read_tethers_obj(path), IoError);
}
