// tests/io/bvh_test.cpp — BVH parser: structure, channel orders, end sites, CRLF, and one test per
// malformed-input error (each must name the file and the right line).
#include <gtest/gtest.h>

#include <fstream>

#include "lf/core/error.h"
#include "lf/io/bvh.h"

namespace {

using lf::io::Bvh;
using lf::io::BvhChannel;
using lf::io::parse_bvh;

// Two joints + an end site; root has 6 channels, child a non-standard XZY order.
const char* kSmall =
    "HIERARCHY\n"
    "ROOT Hips\n"
    "{\n"
    "\tOFFSET 1 2 3\n"
    "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "\tJOINT Chest\n"
    "\t{\n"
    "\t\tOFFSET 0 1.5 0\n"
    "\t\tCHANNELS 3 Xrotation Zrotation Yrotation\n"
    "\t\tEnd Site\n"
    "\t\t{\n"
    "\t\t\tOFFSET 0 0.5 0\n"
    "\t\t}\n"
    "\t}\n"
    "}\n"
    "MOTION\n"
    "Frames: 2\n"
    "Frame Time: .0083333\n"
    "0.5 1 -2 10 20 30 40 50 60\n"
    "1 2 3 -1e1 0 0 .5 -0.25 7\n";

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size())) s.replace(p, from.size(), to);
  return s;
}

/// Runs parse_bvh on `text` and returns the lf::Error message ("" if none was thrown).
std::string error_of(const std::string& text) {
  try {
    parse_bvh(text, "bad.bvh");
  } catch (const lf::Error& e) {
    return e.what();
  }
  return "";
}

TEST(Bvh, ParsesHierarchyChannelsAndMotion) {
  Bvh b = parse_bvh(kSmall, "small.bvh");
  ASSERT_EQ(b.joints.size(), 3u);
  EXPECT_EQ(b.joints[0].name, "Hips");
  EXPECT_EQ(b.joints[0].parent, -1);
  EXPECT_EQ(b.joints[1].name, "Chest");
  EXPECT_EQ(b.joints[1].parent, 0);
  EXPECT_EQ(b.joints[2].name, "Chest_End");
  EXPECT_TRUE(b.joints[2].end_site);
  EXPECT_EQ(b.joints[2].parent, 1);
  EXPECT_DOUBLE_EQ(b.joints[0].offset[2], 3.0);
  EXPECT_DOUBLE_EQ(b.joints[2].offset[1], 0.5);
  const std::vector<BvhChannel> root = {BvhChannel::kXposition, BvhChannel::kYposition, BvhChannel::kZposition,
                                        BvhChannel::kZrotation, BvhChannel::kXrotation, BvhChannel::kYrotation};
  EXPECT_EQ(b.joints[0].channels, root);
  const std::vector<BvhChannel> chest = {BvhChannel::kXrotation, BvhChannel::kZrotation, BvhChannel::kYrotation};
  EXPECT_EQ(b.joints[1].channels, chest);
  EXPECT_EQ(b.joints[1].channel_start, 6);
  EXPECT_TRUE(b.joints[2].channels.empty());
  EXPECT_EQ(b.num_channels(), 9);
  EXPECT_EQ(b.frames, 2);
  EXPECT_NEAR(b.frame_time, 0.0083333, 1e-12);
  ASSERT_EQ(b.motion.sizes().vec(), (std::vector<int64_t>{2, 9}));
  EXPECT_EQ(b.motion.scalar_type(), torch::kFloat64);
  EXPECT_DOUBLE_EQ(b.motion[1][3].item<double>(), -10.0);
  EXPECT_DOUBLE_EQ(b.motion[1][7].item<double>(), -0.25);
  EXPECT_DOUBLE_EQ(b.motion[0][8].item<double>(), 60.0);
  EXPECT_EQ(b.find_joint("Chest"), 1);
  EXPECT_EQ(b.find_joint("Nope"), -1);
}

TEST(Bvh, CrlfSpacesAndBraceOnNameLineGiveTheSameResult) {
  Bvh a = parse_bvh(kSmall, "lf.bvh");
  std::string crlf = replace_all(kSmall, "\n", "\r\n");
  crlf = replace_all(crlf, "\t", "    ");
  crlf = replace_all(crlf, "ROOT Hips\r\n{", "ROOT Hips {");
  Bvh b = parse_bvh(crlf, "crlf.bvh");
  ASSERT_EQ(b.joints.size(), a.joints.size());
  for (size_t i = 0; i < a.joints.size(); ++i) {
    EXPECT_EQ(a.joints[i].name, b.joints[i].name);
    EXPECT_EQ(a.joints[i].channels, b.joints[i].channels);
  }
  EXPECT_TRUE(torch::equal(a.motion, b.motion));
}

TEST(Bvh, ZeroChannelJointsSeveralRootsAndPositionChannelsOnChildren) {
  const char* text =
      "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 3 Yrotation Xrotation Zrotation\n"
      " JOINT B\n {\n  OFFSET 1 0 0\n  CHANNELS 0\n  JOINT C\n  {\n   OFFSET 0 1 0\n"
      "   CHANNELS 4 Zposition Xrotation Xposition Yposition\n  }\n }\n}\n"
      "ROOT Prop\n{\n OFFSET 5 5 5\n}\nMOTION\nFrames: 1\nFrame Time: 0.5\n1 2 3 4 5 6 7\n";
  Bvh b = parse_bvh(text, "multi.bvh");
  ASSERT_EQ(b.joints.size(), 4u);
  EXPECT_EQ(b.joints[3].name, "Prop");
  EXPECT_EQ(b.joints[3].parent, -1);
  EXPECT_EQ(b.joints[2].channel_start, 3);
  EXPECT_EQ(b.joints[3].channel_start, 7);
  EXPECT_EQ(b.num_channels(), 7);
}

TEST(Bvh, ZeroFramesIsValid) {
  std::string t = replace_all(kSmall, "Frames: 2", "Frames: 0");
  t = t.substr(0, t.find("0.5 1 -2"));
  Bvh b = parse_bvh(t, "empty.bvh");
  EXPECT_EQ(b.frames, 0);
  EXPECT_EQ(b.motion.sizes().vec(), (std::vector<int64_t>{0, 9}));
}

struct BadCase {
  const char* what;
  std::string text;
  const char* expect;  // substring of the message, including the line number
};

TEST(Bvh, EachMalformedInputGivesOneClearErrorWithFileAndLine) {
  const std::string s = kSmall;
  const std::vector<BadCase> cases = {
      {"no HIERARCHY", replace_all(s, "HIERARCHY\n", "HIERARCH\n"), "bad.bvh:1: expected the file to start with HIERARCHY"},
      {"missing {", replace_all(s, "\t{\n\t\tOFFSET 0 1.5", "\t\tOFFSET 0 1.5"), "bad.bvh:7: missing '{' after 'Chest', got 'OFFSET'"},
      {"missing }", replace_all(s, "\t\t}\n\t}\n}\n", "\t\t}\n\t}\n"), "bad.bvh:15: missing '}' closing 'Hips' (opened at line 2) before MOTION"},
      {"bad channel", replace_all(s, "Xrotation Zrotation", "Xrot Zrotation"), "bad.bvh:9: bad channel name 'Xrot' for 'Chest'"},
      {"channel count", replace_all(s, "CHANNELS 3 Xrotation", "CHANNELS 4 Xrotation"), "bad.bvh:9: CHANNELS of 'Chest' declares 4 channels but lists 3"},
      {"offset arity", replace_all(s, "OFFSET 0 1.5 0", "OFFSET 0 1.5"), "bad.bvh:8: OFFSET of 'Chest' needs 3 numbers, got 2"},
      {"offset number", replace_all(s, "OFFSET 0 1.5 0", "OFFSET 0 x 0"), "bad.bvh:8: OFFSET of 'Chest': 'x' is not a number"},
      {"unknown keyword", replace_all(s, "\t\tEnd Site\n", "\t\tEnd Sight\n"), "bad.bvh:10: expected 'End Site'"},
      {"missing MOTION", s.substr(0, s.find("MOTION")), "bad.bvh:15: missing MOTION section"},
      {"short frame line", replace_all(s, "40 50 60\n", "40 50\n"), "bad.bvh:19: frame 0 has 8 values, expected 9"},
      {"long frame line", replace_all(s, "40 50 60\n", "40 50 60 70\n"), "bad.bvh:19: frame 0 has 10 values, expected 9"},
      {"non-numeric", replace_all(s, "-0.25", "-0.2.5"), "bad.bvh:20: frame 1: '-0.2.5' is not a number"},
      {"nan", replace_all(s, "-0.25", "nan"), "bad.bvh:20: frame 1: 'nan' is not a number"},
      {"too few frames", replace_all(s, "Frames: 2", "Frames: 3"), "bad.bvh:17: declared Frames: 3 but found 2 frame lines"},
      {"too many frames", replace_all(s, "Frames: 2", "Frames: 1"), "bad.bvh:20: more frame lines than the declared Frames: 1"},
      {"bad Frames line", replace_all(s, "Frames: 2", "Frames 2"), "bad.bvh:17: expected 'Frames: N'"},
      {"bad Frame Time", replace_all(s, "Frame Time: .0083333", "Frame Time: 0"), "bad.bvh:18: expected 'Frame Time: seconds' with seconds > 0"},
      {"no ROOT", replace_all(s, "ROOT Hips", "JOINT Hips"), "bad.bvh:2: expected ROOT, got 'JOINT'"},
      {"root without name", replace_all(s, "ROOT Hips", "ROOT"), "bad.bvh:2: ROOT needs a name"},
      {"end of file in block", s.substr(0, s.find("\t}\n}\n")), "bad.bvh:13: missing '}' closing 'Chest' (opened at line 6), got end of file"},
      {"duplicate channel", replace_all(s, "Xrotation Zrotation Yrotation", "Xrotation Zrotation Xrotation"), "bad.bvh:9: channel Xrotation listed twice"},
      {"no OFFSET", replace_all(s, "\t\tOFFSET 0 1.5 0\n", ""), "bad.bvh:6: 'Chest' has no OFFSET"},
  };
  for (const auto& c : cases) {
    const std::string msg = error_of(c.text);
    EXPECT_NE(msg.find(c.expect), std::string::npos) << c.what << ": got \"" << msg << "\"";
    EXPECT_EQ(msg.find('\n'), std::string::npos) << c.what << ": message must be one line";
  }
}

TEST(Bvh, MissingFileNamesThePath) {
  try {
    lf::io::read_bvh("/nonexistent/x.bvh");
    FAIL() << "no error";
  } catch (const lf::Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/x.bvh: cannot open"), std::string::npos) << e.what();
  }
}

}  // namespace
