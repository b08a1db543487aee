#include "label/label_manifest.h"

#include <gtest/gtest.h>

#include "test_support/test_temp_dir.h"

namespace fls3d {
namespace {

LabelRecord Example(int index, const std::string& frame) {
  LabelRecord r;
  r.index = index;
  r.frame = frame;
  r.status = kLabelOk;
  r.image = "../seq/images/" + frame + ".png";
  r.elevation = frame + ".elevation.npy";
  r.sigma = frame + ".sigma.npy";
  r.mask = frame + ".mask.png";
  r.mask_npy = frame + ".mask.npy";
  r.report = frame + ".report.json";
  r.observable_fraction = 0.8125;
  r.final_cost = 12.345678901234567;
  r.num_training_pixels = 3000;
  return r;
}

void ExpectSame(const LabelRecord& a, const LabelRecord& b) {
  EXPECT_EQ(a.index, b.index);
  EXPECT_EQ(a.frame, b.frame);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.image, b.image);
  EXPECT_EQ(a.elevation, b.elevation);
  EXPECT_EQ(a.sigma, b.sigma);
  EXPECT_EQ(a.mask, b.mask);
  EXPECT_EQ(a.mask_npy, b.mask_npy);
  EXPECT_EQ(a.report, b.report);
  EXPECT_EQ(a.observable_fraction, b.observable_fraction);
  EXPECT_EQ(a.final_cost, b.final_cost);
  EXPECT_EQ(a.num_training_pixels, b.num_training_pixels);
  EXPECT_EQ(a.error, b.error);
}

class LabelManifestTest : public TempDirTest {};

TEST_F(LabelManifestTest, RoundTripsRowsWithQuotedErrorsAndUnknownNumbers) {
  std::vector<LabelRecord> records = {Example(0, "a"), Example(3, "b")};
  LabelRecord failed;
  failed.index = 7;
  failed.frame = "c";
  failed.status = kLabelFailed;
  failed.image = "/abs/images/c.png";
  failed.error = "images/c.png: cannot decode, \"corrupt\"\nsecond line";
  records.push_back(failed);
  const std::string text = LabelManifestCsv(records);
  EXPECT_EQ(text.substr(0, text.find('\n')),
            "index,frame,status,image,elevation,sigma,mask,mask_npy,report,"
            "observable_fraction,final_cost,num_training_pixels,error");
  // The failed row: empty paths and numbers, the error quoted.
  EXPECT_TRUE(Contains(text,
                       "7,c,failed,/abs/images/c.png,,,,,,,,0,\"images/"
                       "c.png: cannot decode, \"\"corrupt\"\"\nsecond "
                       "line\"\n"));
  const std::string path = Path("manifest.csv");
  ASSERT_TRUE(WriteLabelManifest(path, records, nullptr));
  std::vector<LabelRecord> read;
  std::string error;
  ASSERT_TRUE(ReadLabelManifest(path, &read, &error)) << error;
  ASSERT_EQ(read.size(), records.size());
  for (size_t i = 0; i < read.size(); ++i) ExpectSame(read[i], records[i]);
  EXPECT_EQ(read[2].observable_fraction, -1.0);
  EXPECT_EQ(read[2].final_cost, -1.0);
}

TEST_F(LabelManifestTest, ColumnsAreFoundByNameAndCrlfIsAccepted) {
  const std::string text =
      "frame,index,status,image,elevation,sigma,mask,mask_npy,report,"
      "observable_fraction,final_cost,num_training_pixels,error,extra\r\n"
      "x,2,degenerate,i.png,e.npy,s.npy,m.png,m.npy,r.json,0.1,5,0,,z\r\n";
  std::vector<LabelRecord> records;
  std::string error;
  ASSERT_TRUE(ParseLabelManifest(text, "m.csv", &records, &error)) << error;
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0].frame, "x");
  EXPECT_EQ(records[0].index, 2);
  EXPECT_EQ(records[0].status, kLabelDegenerate);
  EXPECT_EQ(records[0].observable_fraction, 0.1);
  EXPECT_EQ(records[0].error, "");
}

TEST_F(LabelManifestTest, BadManifestsNameFileLineAndColumn) {
  const std::string header = LabelManifestCsv({});
  struct Case {
    std::string text, expected;
  } cases[] = {
      {"", "m.csv: empty file"},
      {"index,frame\n", "m.csv:1: header is missing column 'status'"},
      {header + "0,a,done,i,e,s,m,n,r,0.5,1,2,\n",
       "m.csv:2: column 'status': 'done'"},
      {header + "x,a,ok,i,e,s,m,n,r,0.5,1,2,\n",
       "m.csv:2: column 'index': 'x' is not an integer >= 0"},
      {header + "0,a,ok,i,e,s,m,n,r,nan,1,2,\n",
       "m.csv:2: column 'observable_fraction': 'nan'"},
      {header + "0,a,ok,i,e,s,m,n,r,0.5,1,2\n", "m.csv:2: expected 13 fields"},
      {header + "0,a,ok,i,e,s,m,n,r,0.5,1,2,\"open\n",
       "m.csv:2: unterminated quoted field"},
  };
  for (const Case& c : cases) {
    std::vector<LabelRecord> records;
    std::string error;
    EXPECT_FALSE(ParseLabelManifest(c.text, "m.csv", &records, &error))
        << c.text;
    EXPECT_TRUE(Contains(error, c.expected));
    EXPECT_TRUE(IsOneLine(error));
  }
}

TEST_F(LabelManifestTest, RebasesPathsOntoAnotherFolder) {
  EXPECT_EQ(PathRelativeTo("/a/b/c/x.npy", "/a/b"), "c/x.npy");
  EXPECT_EQ(PathRelativeTo("/a/seq/images/x.png", "/a/out"),
            "../seq/images/x.png");
  const LabelRecord r = Example(0, "f");
  const LabelRecord moved =
      RebaseLabelRecord(r, "/data/out/shard_1", "/data/out");
  EXPECT_EQ(moved.elevation, "shard_1/f.elevation.npy");
  EXPECT_EQ(moved.report, "shard_1/f.report.json");
  // ../seq from shard_1 is /data/out/seq.
  EXPECT_EQ(moved.image, "seq/images/f.png");
  LabelRecord absolute = r;
  absolute.image = "/elsewhere/f.png";
  EXPECT_EQ(RebaseLabelRecord(absolute, "/data/out/s", "/data/out").image,
            "../../elsewhere/f.png");
}

TEST(LabelStatusTest, NamesRoundTripAndOtherTextIsRefused) {
  for (LabelStatus s : {kLabelOk, kLabelDegenerate, kLabelUnexplained,
                        kLabelNotConverged, kLabelFailed}) {
    LabelStatus back = s == kLabelOk ? kLabelFailed : kLabelOk;
    ASSERT_TRUE(ParseLabelStatus(LabelStatusName(s), &back));
    EXPECT_EQ(back, s);
  }
  EXPECT_STREQ(LabelStatusName(kLabelNotConverged), "not_converged");
  EXPECT_STREQ(LabelStatusName(kLabelUnexplained), "unexplained");
  EXPECT_EQ(LabelStatusList(),
            "ok, degenerate, unexplained, not_converged or failed");
  LabelStatus untouched = kLabelDegenerate;
  EXPECT_FALSE(ParseLabelStatus("OK", &untouched));
  EXPECT_FALSE(ParseLabelStatus("", &untouched));
  EXPECT_EQ(untouched, kLabelDegenerate);
}

}  // namespace
}  // namespace fls3d
