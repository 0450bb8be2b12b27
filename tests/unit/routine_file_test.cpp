// The routine file (SPEC §9): SHA-256 against FIPS 180-4's examples, round trips, and every
// refusal with its reason.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>

#include "core/body_frame.hpp"
#include "core/routine_file.hpp"
#include "io/sha256.hpp"
#include "synthetic_person.hpp"

namespace tandem {
namespace {

std::string sha(std::string_view s) {
  return io::sha256Hex(s);
}

TEST(Sha256, MatchesTheFipsExamples) {
  EXPECT_EQ(sha(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  // One million 'a', in uneven parts: the parts hash as one buffer.
  const std::string piece(997, 'a');
  std::vector<std::span<const std::byte>> parts;
  std::size_t left = 1'000'000;
  while (left > 0) {
    const std::size_t n = std::min(left, piece.size());
    parts.push_back(std::as_bytes(std::span(piece.data(), n)));
    left -= n;
  }
  EXPECT_EQ(io::sha256Hex(parts), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

Routine sampleRoutine() {
  Routine r;
  r.id = "arm-raise";
  r.version = 3;
  r.name = "Arm raise";
  r.description = "Raise both arms sideways.\nLower them slowly \\ evenly. Größe ✓";
  r.author = "Tandem test";
  r.recorded = "2026-12-15";
  r.nu[3] = 12.5f;
  const auto sensor = test::perform(test::armRaise, 90);
  auto frame = bodyFrameOfRecording(sensor);
  EXPECT_TRUE(frame);
  r.frames.resize(sensor.size());
  for (std::size_t k = 0; k < sensor.size(); ++k) toBodyFrame(sensor[k], *frame, r.frames[k]);
  r.steps = {{0, 44, "Arms up"}, {45, 89, "Arms down"}};
  return r;
}

std::string text(const std::vector<std::byte>& b) {
  return std::string(reinterpret_cast<const char*>(b.data()), b.size());
}

// The file with its sha256 line recomputed: a header edited by hand (or by an attacker who knows
// the format) that only the other checks can refuse.
std::string resealed(std::string file) {
  const std::size_t shaAt = file.find("sha256: ");
  const std::size_t dataAt = file.find("\nend\n", shaAt) + 5;
  file.replace(shaAt + 8, 64,
               io::sha256Hex(std::string(file.substr(0, shaAt)) + file.substr(dataAt)));
  return file;
}

std::string refusal(const std::string& file) {
  auto r = decodeRoutine(std::as_bytes(std::span(file.data(), file.size())), io::sha256Hex);
  if (r) return "(decoded)";
  EXPECT_EQ(r.error().code, ErrorCode::BadInput);
  return r.error().message;
}

std::string encodeAnyway(const Routine& r) {
  return text(encodeRoutine(r, io::sha256Hex));
}

std::string replaced(std::string s, std::string_view from, std::string_view to) {
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

TEST(RoutineFile, RoundTripsEveryField) {
  const Routine r = sampleRoutine();
  ASSERT_TRUE(validateRoutine(r)) << validateRoutine(r).error().message;
  const auto file = encodeRoutine(r, io::sha256Hex);
  auto back = decodeRoutine(file, io::sha256Hex);
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->id, r.id);
  EXPECT_EQ(back->version, r.version);
  EXPECT_EQ(back->name, r.name);
  EXPECT_EQ(back->description, r.description);
  EXPECT_EQ(back->author, r.author);
  EXPECT_EQ(back->recorded, r.recorded);
  EXPECT_EQ(back->steps, r.steps);
  EXPECT_EQ(back->nu, r.nu);
  ASSERT_EQ(back->frames.size(), r.frames.size());
  for (std::size_t k = 0; k < r.frames.size(); ++k) {
    EXPECT_EQ(back->frames[k].timestampUs, r.frames[k].timestampUs);
    EXPECT_EQ(back->frames[k].state, r.frames[k].state);
    for (std::size_t j = 0; j < kJointCount; ++j) {
      ASSERT_EQ(back->frames[k].position[j], r.frames[k].position[j]) << k << " " << j;  // exact
    }
  }
  // Re-encoding gives the same bytes, and the hash is the file's sha256 line.
  EXPECT_EQ(encodeRoutine(*back, io::sha256Hex), file);
  EXPECT_NE(text(file).find("sha256: " + contentHash(r, io::sha256Hex) + "\n"), std::string::npos);
  EXPECT_EQ(text(file).size(), text(file).find("\nend\n") + 5 + 90 * kRoutineFrameBytes);
}

TEST(RoutineFile, TheHeaderIsReadableText) {
  const std::string t = encodeAnyway(sampleRoutine());
  EXPECT_TRUE(t.starts_with("tandem-routine 1\nid: arm-raise\nversion: 3\nname: Arm raise\n"));
  EXPECT_NE(t.find("\nstep: 45 89 Arms down\n"), std::string::npos);
  EXPECT_NE(t.find("\nnu: 30 30 30 12.5 "), std::string::npos);
  EXPECT_NE(t.find("\nframes: 90\n"), std::string::npos);
}

TEST(RoutineFile, AnyContentChangeChangesTheHash) {
  const Routine r = sampleRoutine();
  Routine moved = r;
  moved.frames[40].position[7].x() += 1e-6f;
  Routine renamed = r;
  renamed.name = "Arm raise 2";
  EXPECT_NE(contentHash(r, io::sha256Hex), contentHash(moved, io::sha256Hex));
  EXPECT_NE(contentHash(r, io::sha256Hex), contentHash(renamed, io::sha256Hex));
  EXPECT_EQ(contentHash(r, io::sha256Hex), contentHash(sampleRoutine(), io::sha256Hex));
}

TEST(RoutineFile, RefusesWhatIsNotARoutineOrNotThisFormat) {
  const std::string good = encodeAnyway(sampleRoutine());
  EXPECT_NE(refusal("").find("not a routine file"), std::string::npos);
  EXPECT_NE(refusal("# tandem-skeleton-csv 1\n").find("not a routine file"), std::string::npos);
  EXPECT_NE(refusal(resealed(replaced(good, "tandem-routine 1", "tandem-routine 5")))
                .find("routine format 5 is not one this firmware reads (it reads formats 1 to 4)"),
            std::string::npos);
  EXPECT_NE(refusal(resealed(replaced(good, "frame-layout: i64le", "frame-layout: f64le")))
                .find("unknown frame layout"),
            std::string::npos);
}

TEST(RoutineFile, RefusesDamageWithItsReason) {
  const std::string good = encodeAnyway(sampleRoutine());
  const std::size_t dataAt = good.find("\nend\n") + 5;
  std::string flipped = good;
  flipped[dataAt + 1000] = static_cast<char>(flipped[dataAt + 1000] ^ 0x10);
  EXPECT_NE(refusal(flipped).find("checksum mismatch"), std::string::npos);
  EXPECT_NE(refusal(replaced(good, "name: Arm raise", "name: Arm raisE")).find("checksum mismatch"),
            std::string::npos);
  EXPECT_NE(refusal(good.substr(0, good.size() - 1)).find("truncated: 24119 bytes of frame data"),
            std::string::npos);
  EXPECT_NE(refusal(good.substr(0, good.find("sha256:"))).find("no 'end' line"), std::string::npos);
  EXPECT_NE(refusal(good + "x").find("1 bytes after the last frame"), std::string::npos);
}

TEST(RoutineFile, RefusesHeadersOutOfOrderOrMalformed) {
  const std::string good = encodeAnyway(sampleRoutine());
  auto why = [&](std::string_view from, std::string_view to) {
    return refusal(resealed(replaced(good, from, to)));
  };
  EXPECT_EQ(why("id: arm-raise\nversion: 3\n", "version: 3\nid: arm-raise\n"),
            "line 2: expected 'id:', found 'version: 3'");
  EXPECT_EQ(why("id: arm-raise", "id: Arm_Raise"),
            "line 2: id 'Arm_Raise' may hold only a-z, 0-9 and '-'");
  EXPECT_EQ(why("version: 3", "version: -3"), "line 3: version must be a whole number from 1");
  EXPECT_EQ(why("version: 3", "version: 0"), "line 3: version must be a whole number from 1");
  EXPECT_EQ(why("name: Arm raise", "name: "), "line 4: name is empty");
  EXPECT_EQ(why("name: Arm raise", "name: " + std::string(81, 'x')),
            "line 4: name has 81 bytes, more than the 80 allowed");
  EXPECT_EQ(why("name: Arm raise", "name: Arm\x01raise"),
            "line 4: name is not printable UTF-8 (control characters or bad bytes)");
  EXPECT_EQ(why("name: Arm raise", "name: Arm \xc3\x28 raise"),
            "line 4: name is not printable UTF-8 (control characters or bad bytes)");
  EXPECT_EQ(why("Lower them", "\\qLower them"), "line 5: description: unknown escape '\\q'");
  EXPECT_EQ(why("recorded: 2026-12-15", "recorded: 2026-02-30"),
            "line 7: recorded date '2026-02-30' is not a date");
  EXPECT_EQ(why("recorded: 2026-12-15", "recorded: 15.12.2026"),
            "line 7: recorded date '15.12.2026' is not YYYY-MM-DD");
  EXPECT_EQ(why("nu: 30 30 30 12.5", "nu: 30 30 30 nan"),
            "line 8: nu of Head must be finite, above 0 and at most 1000");
  EXPECT_EQ(why("nu: 30 30 30 12.5", "nu: 30 30 30"),
            "line 8: nu must have 20 numbers, one per joint");
  EXPECT_EQ(why("nu: 30 30 30 12.5", "nu: 30 30 30 12.5 7"),
            "line 8: nu must have 20 numbers, one per joint");
  EXPECT_EQ(why("nu: 30 30 30 12.5", "nu: 30 30 30 1e9"),
            "line 8: nu of Head must be finite, above 0 and at most 1000");
  EXPECT_EQ(why("step: 0 44 Arms up", "step: zero 44 Arms up"),
            "line 9: step must read 'step: FIRST LAST caption'");
  EXPECT_EQ(why("frames: 90", "frames: 9"),
            "line 11: frames must be a whole number from 30 to 18000");
  EXPECT_EQ(why("frames: 90", "frames: 90000"),
            "line 11: frames must be a whole number from 30 to 18000");
  EXPECT_EQ(why("frames: 90", "colour: blue"), "line 11: expected 'frames:', found 'colour: blue'");
  EXPECT_NE(refusal(replaced(good, "\nend\n", "\nfin\n")).find("no 'end' line"), std::string::npos);
  EXPECT_EQ(refusal(resealed(replaced(good, "name: Arm raise", "name: " + std::string(9000, 'x')))),
            "line 4: longer than 8192 bytes");
}

TEST(RoutineFile, RefusesStepsOutsideOrOverlapping) {
  auto why = [](std::vector<RoutineStep> steps) {
    Routine r = sampleRoutine();
    r.steps = std::move(steps);
    const std::string v = validateRoutine(r) ? "" : validateRoutine(r).error().message;
    const std::string d = refusal(encodeAnyway(r));
    EXPECT_EQ(v, d);  // the value and the file are checked alike
    return d;
  };
  EXPECT_EQ(why({{0, 90, "Too far"}}), "step 1 ends at frame 90, past the last frame 89");
  EXPECT_EQ(why({{10, 5, "Backwards"}}), "step 1 ends before it starts");
  EXPECT_EQ(why({{0, 44, "A"}, {44, 60, "B"}}), "step 2 overlaps or precedes step 1");
  EXPECT_EQ(why({{0, 44, ""}}), "step 1 caption is empty");
  std::vector<RoutineStep> many;
  for (std::uint32_t k = 0; k < 65; ++k) many.push_back({k, k, "s"});
  EXPECT_EQ(refusal(encodeAnyway([&] {
              Routine r = sampleRoutine();
              r.steps = many;
              return r;
            }())),
            "line 73: more than 64 steps");
}

TEST(RoutineFile, RefusesImplausibleFrames) {
  auto why = [](auto&& edit) {
    Routine r = sampleRoutine();
    edit(r);
    const std::string d = refusal(encodeAnyway(r));
    EXPECT_FALSE(validateRoutine(r));
    return d;
  };
  EXPECT_EQ(why([](Routine& r) {
              r.frames[7].position[5].y() = std::numeric_limits<float>::quiet_NaN();
            }),
            "frame 7: ElbowLeft: not a finite number");
  EXPECT_EQ(
      why([](Routine& r) { r.frames[7].position[5].y() = std::numeric_limits<float>::infinity(); }),
      "frame 7: ElbowLeft: not a finite number");
  EXPECT_EQ(why([](Routine& r) { r.frames[8].position[19].z() = -6.0f; }),
            "frame 8: FootRight: more than 5 m from the hips");
  EXPECT_EQ(why([](Routine& r) { r.frames[9].timestampUs = r.frames[8].timestampUs; }),
            "frame 9: time does not increase");
  EXPECT_EQ(why([](Routine& r) {
              for (std::size_t k = 50; k < r.frames.size(); ++k)
                r.frames[k].timestampUs += 2'000'000;
            }),
            "frame 50: gap of 2033333 us, over 1 s");
  EXPECT_EQ(why([](Routine& r) { r.frames[0].timestampUs = -1; }), "frame 0: negative time");
  EXPECT_EQ(why([](Routine& r) { r.frames[3].state[2] = static_cast<TrackingState>(7); }),
            "frame 3: ShoulderCenter: unknown tracking state 7");
  EXPECT_EQ(
      why([](Routine& r) { r.frames[4].position[7] = r.frames[4].position[6] + Vec3(0, 1.5f, 0); }),
      "frame 4: the left hand is 1.50 m long, not a human limb");
  // A hand glued to its wrist in every frame: the median, not one frame, is implausible.
  EXPECT_EQ(
      why([](Routine& r) {
        for (Skeleton& s : r.frames) s.position[11] = s.position[10];
      }),
      "the right hand is 0.000 m long (median over the frames), outside the plausible 0.02 to "
      "0.80 m");
  EXPECT_EQ(why([](Routine& r) {
              r.frames.resize(29);
              r.steps.clear();
            }),
            "line 9: frames must be a whole number from 30 to 18000");
  Routine shortOne = sampleRoutine();
  shortOne.frames.resize(29);
  shortOne.steps.clear();
  EXPECT_EQ(validateRoutine(shortOne).error().message, "29 frames; a routine has 30 to 18000");
}

TEST(RoutineFile, IgnoresTheLengthsOfUntrackedLimbs) {
  Routine r = sampleRoutine();
  r.frames[4].position[7] = r.frames[4].position[6] + Vec3(0, 1.5f, 0);
  r.frames[4].state[7] = TrackingState::NotTracked;
  EXPECT_TRUE(decodeRoutine(encodeRoutine(r, io::sha256Hex), io::sha256Hex));
}

TEST(RoutineFile, RefusesAnOversizedFileBeforeReadingIt) {
  const std::vector<std::byte> huge(kMaxRoutineFileBytes + 1);
  auto r = decodeRoutine(huge, io::sha256Hex);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("more than a routine can"), std::string::npos);
}

// Further takes of the expert, each in its own body frame.
Routine severalTakes() {
  Routine r = sampleRoutine();
  for (std::size_t frames : {80, 100}) {
    const auto sensor = test::perform(test::armRaise, frames, 1.70f);
    auto frame = bodyFrameOfRecording(sensor);
    EXPECT_TRUE(frame);
    std::vector<Skeleton>& take = r.moreTakes.emplace_back(sensor.size());
    for (std::size_t k = 0; k < sensor.size(); ++k) toBodyFrame(sensor[k], *frame, take[k]);
  }
  return r;
}

TEST(RoutineFile, RoundTripsSeveralTakes) {
  const Routine r = severalTakes();
  ASSERT_TRUE(validateRoutine(r)) << validateRoutine(r).error().message;
  const auto file = encodeRoutine(r, io::sha256Hex);
  const std::string t = text(file);
  EXPECT_TRUE(t.starts_with("tandem-routine 2\n"));
  EXPECT_NE(t.find("\nframes: 90\nmore-takes: 80 100\nframe-layout: "), std::string::npos);
  EXPECT_EQ(t.size(), t.find("\nend\n") + 5 + 270 * kRoutineFrameBytes);
  auto back = decodeRoutine(file, io::sha256Hex);
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->formatVersion, 2u);
  ASSERT_EQ(back->takes(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    ASSERT_EQ(back->take(k).size(), r.take(k).size());
    for (std::size_t f = 0; f < r.take(k).size(); ++f) {
      EXPECT_EQ(back->take(k)[f].timestampUs, r.take(k)[f].timestampUs);
      EXPECT_EQ(back->take(k)[f].position, r.take(k)[f].position) << k << " " << f;  // exact
    }
  }
  EXPECT_EQ(encodeRoutine(*back, io::sha256Hex), file);
  EXPECT_NE(t.find("sha256: " + contentHash(r, io::sha256Hex) + "\n"), std::string::npos);
  // A take is content: dropping one changes the hash.
  Routine fewer = r;
  fewer.moreTakes.pop_back();
  EXPECT_NE(contentHash(fewer, io::sha256Hex), contentHash(r, io::sha256Hex));
}

// A routine of one take is written as format 1, byte for byte as before several takes existed:
// the files on every box, and the content hashes the session database keys them by, stay valid.
// The shipped routines carry their tracker's floor, per frame too (format 4), and read back byte
// for byte.
TEST(RoutineFile, OneTakeFilesKeepFormatOne) {
  const std::string t = encodeAnyway(sampleRoutine());
  EXPECT_TRUE(t.starts_with("tandem-routine 1\n"));
  EXPECT_EQ(t.find("more-takes"), std::string::npos);
  EXPECT_EQ(t.find("tracker-floor"), std::string::npos);
  for (const char* id : {"bar-curl", "marching"}) {
    const std::string path =
        std::string(TANDEM_SOURCE_DIR) + "/firmware/routines/" + id + ".routine";
    std::FILE* f = std::fopen(path.c_str(), "rb");
    ASSERT_NE(f, nullptr) << path;
    std::string bytes;
    char buf[65536];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) bytes.append(buf, n);
    std::fclose(f);
    auto r = decodeRoutine(std::as_bytes(std::span(bytes.data(), bytes.size())), io::sha256Hex);
    ASSERT_TRUE(r) << id << ": " << r.error().message;
    EXPECT_EQ(r->formatVersion, 4u);
    EXPECT_EQ(r->takes(), 1u);
    EXPECT_TRUE(r->trackerFloor) << id;
    EXPECT_EQ(r->trackerLiveFloor.size(), r->frames.size()) << id;
    EXPECT_EQ(text(encodeRoutine(*r, io::sha256Hex)), bytes) << id;
  }
}

// Format 3: the tracker's floor, one number per joint after the takes; the oldest format that
// holds the rest otherwise (a routine without one is written as before).
TEST(RoutineFile, RoundTripsTheTrackersFloor) {
  Routine r = sampleRoutine();
  JointCosts floor{};
  floor[index(Joint::ElbowLeft)] = 0.375f;
  floor[index(Joint::Spine)] = 0.0625f;
  r.trackerFloor = floor;
  ASSERT_TRUE(validateRoutine(r)) << validateRoutine(r).error().message;
  const std::string t = encodeAnyway(r);
  EXPECT_TRUE(t.starts_with("tandem-routine 3\n"));
  EXPECT_NE(t.find("\nframes: 90\nmore-takes:\ntracker-floor: 0 0.0625 0 0 0 0.375 0"),
            std::string::npos)
      << t.substr(0, 600);
  auto back = decodeRoutine(std::as_bytes(std::span(t.data(), t.size())), io::sha256Hex);
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->formatVersion, 3u);
  ASSERT_TRUE(back->trackerFloor);
  EXPECT_EQ(*back->trackerFloor, floor);
  EXPECT_EQ(encodeAnyway(*back), t);
  // The floor is content.
  Routine other = r;
  (*other.trackerFloor)[index(Joint::ElbowLeft)] = 0.5f;
  EXPECT_NE(contentHash(other, io::sha256Hex), contentHash(r, io::sha256Hex));
  // With several takes, after them.
  Routine takes = severalTakes();
  takes.trackerFloor = floor;
  EXPECT_NE(encodeAnyway(takes).find("\nmore-takes: 80 100\ntracker-floor: 0 0.0625 "),
            std::string::npos);
  // Refused: a negative or non-finite floor, a short list, a format 2 file holding one, a format 3
  // file without one.
  Routine negative = r;
  (*negative.trackerFloor)[3] = -0.1f;
  EXPECT_EQ(validateRoutine(negative).error().message,
            "tracker-floor of Head must be finite, from 0 to 10");
  EXPECT_EQ(refusal(encodeAnyway(negative)),
            "line 13: tracker-floor of Head must be finite, from 0 to 10");
  EXPECT_EQ(refusal(resealed(replaced(t, "tracker-floor: 0 0.0625", "tracker-floor: 0.0625"))),
            "line 13: tracker-floor must have 20 numbers, one per joint");
  EXPECT_EQ(refusal(resealed(replaced(t, "tracker-floor: 0 0.0625", "tracker-floor: 0 x"))),
            "line 13: tracker-floor: 'x' is not a number");
  EXPECT_EQ(refusal(resealed(replaced(t, "tracker-floor: 0 0.0625", "tracker-floor: 0 inf"))),
            "line 13: tracker-floor of Spine must be finite, from 0 to 10");
  EXPECT_NE(refusal(resealed(replaced(t, "tandem-routine 3", "tandem-routine 2")))
                .find("line 13: expected 'frame-layout:', found 'tracker-floor:"),
            std::string::npos);
  const std::string noFloor = t.substr(0, t.find("tracker-floor:")) +
                              t.substr(t.find("\n", t.find("tracker-floor:")) + 1);
  EXPECT_NE(refusal(resealed(noFloor)).find("line 13: expected 'tracker-floor:', found 'frame-layout:"),
            std::string::npos);
}

// Format 4: the tracker's floor at each frame of the first take, its rows after the takes'
// frames under the checksum; a format 3 file (no live floor) is read as before.
TEST(RoutineFile, RoundTripsTheTrackersLiveFloor) {
  Routine r = sampleRoutine();
  JointCosts floor{};
  floor[index(Joint::KneeLeft)] = 0.25f;
  r.trackerFloor = floor;
  const std::string formatThree = encodeAnyway(r);
  r.trackerLiveFloor.assign(r.frames.size(), JointCosts{});
  for (std::size_t k = 0; k < r.frames.size(); ++k)
    r.trackerLiveFloor[k][index(Joint::KneeLeft)] = 0.01f * static_cast<float>(k);
  ASSERT_TRUE(validateRoutine(r)) << validateRoutine(r).error().message;
  const std::string t = encodeAnyway(r);
  EXPECT_TRUE(t.starts_with("tandem-routine 4\n"));
  EXPECT_NE(t.find("\ntracker-live-floor: 90\nframe-layout: "), std::string::npos)
      << t.substr(0, 600);
  EXPECT_EQ(t.size(), formatThree.size() + std::string_view("tracker-live-floor: 90\n").size() +
                          90 * kRoutineLiveFloorBytes);
  auto back = decodeRoutine(std::as_bytes(std::span(t.data(), t.size())), io::sha256Hex);
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->formatVersion, 4u);
  EXPECT_EQ(back->trackerLiveFloor, r.trackerLiveFloor);
  EXPECT_EQ(back->frames.size(), r.frames.size());
  EXPECT_EQ(encodeAnyway(*back), t);
  // The older format still reads, without a live floor.
  EXPECT_TRUE(formatThree.starts_with("tandem-routine 3\n"));
  auto old = decodeRoutine(std::as_bytes(std::span(formatThree.data(), formatThree.size())),
                           io::sha256Hex);
  ASSERT_TRUE(old) << old.error().message;
  EXPECT_EQ(old->formatVersion, 3u);
  EXPECT_TRUE(old->trackerLiveFloor.empty());
  // The live floor is content.
  Routine other = r;
  other.trackerLiveFloor[7][index(Joint::KneeLeft)] = 0.5f;
  EXPECT_NE(contentHash(other, io::sha256Hex), contentHash(r, io::sha256Hex));
  // Refused: a row per frame or none, a negative or non-finite value, no session floor, a count
  // that is not the first take's, rows cut short or a checksum over other rows.
  Routine shortFloor = r;
  shortFloor.trackerLiveFloor.pop_back();
  EXPECT_EQ(validateRoutine(shortFloor).error().message,
            "tracker-live-floor has 89 frames, the first take 90");
  Routine negative = r;
  negative.trackerLiveFloor[3][index(Joint::Head)] = -0.1f;
  EXPECT_EQ(validateRoutine(negative).error().message,
            "tracker-live-floor frame 3: Head must be finite, from 0 to 10");
  EXPECT_EQ(refusal(encodeAnyway(negative)),
            "tracker-live-floor frame 3: Head must be finite, from 0 to 10");
  Routine alone = r;
  alone.trackerFloor.reset();
  EXPECT_EQ(validateRoutine(alone).error().message, "a tracker-live-floor needs the tracker-floor");
  EXPECT_EQ(refusal(resealed(replaced(t, "tracker-live-floor: 90", "tracker-live-floor: 89"))),
            "line 14: tracker-live-floor must be the first take's frame count, 90");
  EXPECT_NE(refusal(t.substr(0, t.size() - kRoutineLiveFloorBytes)).find("and the live floor"),
            std::string::npos);
  std::string damaged = t;
  damaged[damaged.size() - 3] = static_cast<char>(damaged[damaged.size() - 3] ^ 0x01);
  EXPECT_NE(refusal(damaged).find("checksum mismatch"), std::string::npos);
  // A format 3 file holds no live floor: its line there is refused.
  EXPECT_NE(refusal(resealed(replaced(t, "tandem-routine 4", "tandem-routine 3")))
                .find("line 14: expected 'frame-layout:', found 'tracker-live-floor:"),
            std::string::npos);
}

TEST(RoutineFile, ChecksEveryTake) {
  const Routine r = severalTakes();
  auto why = [&](auto&& edit) {
    Routine e = r;
    edit(e);
    const std::string v = validateRoutine(e) ? "" : validateRoutine(e).error().message;
    const std::string d = refusal(encodeAnyway(e));
    EXPECT_EQ(v, d);  // the value and the file are checked alike
    return d;
  };
  EXPECT_EQ(why([](Routine& e) {
              e.moreTakes[1][3].position[5].y() = std::numeric_limits<float>::quiet_NaN();
            }),
            "take 3 frame 3: ElbowLeft: not a finite number");
  EXPECT_EQ(why([](Routine& e) { e.moreTakes[0][9].timestampUs = e.moreTakes[0][8].timestampUs; }),
            "take 2 frame 9: time does not increase");
  Routine tooMany = r;
  while (tooMany.takes() <= kMaxRoutineTakes) tooMany.moreTakes.push_back(r.moreTakes[0]);
  EXPECT_EQ(validateRoutine(tooMany).error().message, "6 takes, more than the 5 allowed");
  EXPECT_EQ(refusal(encodeAnyway(tooMany)), "line 12: more than 5 takes in all");
  Routine shortTake = r;
  shortTake.moreTakes[0].resize(29);
  EXPECT_EQ(validateRoutine(shortTake).error().message,
            "take 2: 29 frames; a take has 30 to 18000");

  const std::string good = encodeAnyway(r);
  EXPECT_EQ(refusal(resealed(replaced(good, "more-takes: 80 100", "more-takes: 80 x"))),
            "line 12: more-takes: each take has a whole number of frames from 30 to 18000");
  // An empty list is a format-2 routine of one take (one with the author's cues): the further
  // takes' frames are then bytes after the last frame.
  EXPECT_NE(refusal(resealed(replaced(good, "more-takes: 80 100", "more-takes:")))
                .find("bytes after the last frame"),
            std::string::npos);
  EXPECT_NE(refusal(resealed(replaced(good, "more-takes: 80 100\n", "")))
                .find("line 12: expected 'more-takes:', found 'frame-layout:"),
            std::string::npos);
  EXPECT_NE(refusal(good.substr(0, good.size() - kRoutineFrameBytes)).find("truncated"),
            std::string::npos);
  // A format 1 file holds one take: a more-takes line there is refused.
  EXPECT_EQ(refusal(resealed(replaced(good, "tandem-routine 2", "tandem-routine 1"))),
            "line 12: expected 'frame-layout:', found 'more-takes: 80 100'");
}

TEST(Routine, StepAtAndDuration) {
  const Routine r = sampleRoutine();
  ASSERT_NE(r.stepAt(44), nullptr);
  EXPECT_EQ(r.stepAt(44)->caption, "Arms up");
  EXPECT_EQ(r.stepAt(45)->caption, "Arms down");
  EXPECT_EQ(r.stepAt(90), nullptr);
  EXPECT_NEAR(r.durationSeconds(), 3.0, 0.01);
}

}  // namespace
}  // namespace tandem
