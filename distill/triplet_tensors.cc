#include "distill/triplet_tensors.h"

#include "distill/torch_warp.h"

namespace fls3d {

torch::Tensor ImageTensor(const Image& image) {
  return torch::from_blob(const_cast<float*>(image.data()),
                          {1, image.rows(), image.cols()}, torch::kFloat32)
      .clone();
}

torch::Tensor MaskTensor(const Mask& mask) {
  torch::Tensor out =
      torch::empty({1, mask.rows(), mask.cols()}, torch::kFloat32);
  float* data = out.data_ptr<float>();
  for (size_t i = 0; i < mask.size(); ++i) data[i] = mask[i] != 0 ? 1.f : 0.f;
  return out;
}

TripletTensors ToTensors(const ElevationProblemData& problem) {
  TripletTensors t;
  t.target = ImageTensor(problem.target);
  t.mask = MaskTensor(problem.mask);
  std::vector<torch::Tensor> sources;
  std::vector<Rigid3d> motions;
  for (const ElevationSource& s : problem.sources) {
    sources.push_back(ImageTensor(s.image));
    motions.push_back(s.source_from_target);
  }
  t.sources = torch::stack(sources);
  MotionTensors(motions, &t.rotations, &t.translations);
  return t;
}

}  // namespace fls3d
