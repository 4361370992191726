#include "nn/sequential.hpp"

#include <algorithm>

#include "core/archive.hpp"
#include "core/error.hpp"

namespace rlrepro::nn {
namespace {

std::string shape_text(const std::vector<int64_t>& s) { return format_shape(s); }

}  // namespace

template <typename T>
Sequential<T>::Sequential(int input_dim) : input_dim_(input_dim), output_dim_(input_dim) {
  if (input_dim <= 0) fail("Sequential: input_dim must be positive, got ", input_dim);
}

template <typename T>
Sequential<T>::Sequential(const Sequential& o)
    : input_dim_(o.input_dim_), output_dim_(o.output_dim_), layers_(o.layers_), offsets_(o.offsets_),
      dims_(o.dims_), params_(o.params_), grads_(o.grads_) {
  rebind();
}

template <typename T>
Sequential<T>::Sequential(Sequential&& o) noexcept
    : input_dim_(o.input_dim_), output_dim_(o.output_dim_), layers_(std::move(o.layers_)),
      offsets_(std::move(o.offsets_)), dims_(std::move(o.dims_)), params_(std::move(o.params_)),
      grads_(std::move(o.grads_)) {
  rebind();
}

template <typename T>
Sequential<T>& Sequential<T>::operator=(const Sequential& o) {
  if (this == &o) return *this;
  input_dim_ = o.input_dim_;
  output_dim_ = o.output_dim_;
  layers_ = o.layers_;
  offsets_ = o.offsets_;
  dims_ = o.dims_;
  params_ = o.params_;
  grads_ = o.grads_;
  rebind();
  return *this;
}

template <typename T>
Sequential<T>& Sequential<T>::operator=(Sequential&& o) noexcept {
  if (this == &o) return *this;
  input_dim_ = o.input_dim_;
  output_dim_ = o.output_dim_;
  layers_ = std::move(o.layers_);
  offsets_ = std::move(o.offsets_);
  dims_ = std::move(o.dims_);
  params_ = std::move(o.params_);
  grads_ = std::move(o.grads_);
  rebind();
  return *this;
}

template <typename T>
void Sequential<T>::rebind() {
  for (size_t i = 0; i < layers_.size(); ++i) {
    T* p = params_.data() + offsets_[i];
    T* g = grads_.data() + offsets_[i];
    std::visit(
        [&](auto& l) {
          if constexpr (!std::is_same_v<std::decay_t<decltype(l)>, Activation>) l.bind(p, g);
        },
        layers_[i]);
  }
}

template <typename T>
void Sequential<T>::append(Layer layer, Eigen::Index n_params, int out_dim) {
  if (input_dim_ <= 0) fail("Sequential: construct with an input dimension before adding layers");
  const Eigen::Index old = params_.size();
  offsets_.push_back(old);
  params_.conservativeResize(old + n_params);
  grads_.conservativeResize(old + n_params);
  params_.tail(n_params).setZero();
  grads_.tail(n_params).setZero();
  layers_.push_back(std::move(layer));
  dims_.push_back(out_dim);
  output_dim_ = out_dim;
  rebind();
}

template <typename T>
Sequential<T>& Sequential<T>::linear(int out_features) {
  Linear<T> l(output_dim_, out_features);
  const Eigen::Index n = l.param_count();
  append(std::move(l), n, out_features);
  return *this;
}

template <typename T>
Sequential<T>& Sequential<T>::conv2d(const Conv2dSpec& spec) {
  spec.validate();
  if (spec.input_size() != output_dim_)
    fail("Sequential::conv2d: layer ", layers_.size(), " expects ", spec.in_channels, "x", spec.in_height, "x",
         spec.in_width, " = ", spec.input_size(), " inputs, but the previous layer gives ", output_dim_);
  Conv2d<T> c(spec);
  const Eigen::Index n = c.param_count();
  append(std::move(c), n, spec.output_size());
  return *this;
}

template <typename T>
Sequential<T>& Sequential<T>::activation(Activation a) {
  append(a, 0, output_dim_);
  return *this;
}

template <typename T>
std::string Sequential<T>::describe() const {
  std::string s = cat(input_dim_);
  for (const auto& layer : layers_) {
    if (auto* l = std::get_if<Linear<T>>(&layer)) s += cat(" -> linear ", l->out_features());
    else if (auto* c = std::get_if<Conv2d<T>>(&layer)) {
      const auto& sp = c->spec();
      s += cat(" -> conv ", sp.in_channels, "x", sp.in_height, "x", sp.in_width, " k", sp.kernel, " s", sp.stride, " p",
               sp.padding, " -> ", sp.out_channels, "x", sp.out_height(), "x", sp.out_width());
    } else s += cat(" -> ", activation_name(std::get<Activation>(layer)));
  }
  return s;
}

template <typename T>
bool Sequential<T>::same_architecture(const Sequential& o) const {
  return describe() == o.describe();
}

template <typename T>
typename Sequential<T>::Workspace Sequential<T>::make_workspace(int max_batch) const {
  if (max_batch <= 0) fail("Sequential::make_workspace: max_batch must be positive, got ", max_batch);
  Workspace ws;
  ws.max_batch = max_batch;
  ws.input.setZero(input_dim_, max_batch);
  ws.conv.resize(layers_.size());
  int widest = input_dim_;
  int previous_buffer = -1;
  bool previous_parametric = false;
  for (size_t i = 0; i < layers_.size(); ++i) {
    widest = std::max(widest, dims_[i]);
    const bool is_activation = std::holds_alternative<Activation>(layers_[i]);
    // An activation works in place on the output of the parametric layer below it; otherwise (at
    // the input, or after another activation, whose backward still needs its own output) it
    // gets a buffer of its own.
    if (is_activation && previous_parametric) {
      ws.output_of.push_back(previous_buffer);
    } else {
      ws.outputs.emplace_back(Mat<T>::Zero(dims_[i], max_batch));
      previous_buffer = int(ws.outputs.size()) - 1;
      ws.output_of.push_back(previous_buffer);
    }
    if (auto* c = std::get_if<Conv2d<T>>(&layers_[i])) ws.conv[i].resize(c->spec(), max_batch);
    previous_parametric = !is_activation;
  }
  ws.grad_a.setZero(widest, max_batch);
  ws.grad_b.setZero(widest, max_batch);
  return ws;
}

template <typename T>
Eigen::Block<Mat<T>> Sequential<T>::forward(const ConstMatRef<T>& x, Workspace& ws) const {
  const Eigen::Index batch = x.cols();
  if (x.rows() != input_dim_) fail("Sequential::forward: input has ", x.rows(), " rows, the network expects ", input_dim_);
  if (batch > ws.max_batch || batch <= 0)
    fail("Sequential::forward: batch ", batch, " outside the workspace's 1..", ws.max_batch);
  if (ws.output_of.size() != layers_.size() || ws.input.rows() != input_dim_)
    fail("Sequential::forward: workspace was made for a different network (", ws.output_of.size(), " layers, this one has ",
         layers_.size(), ")");
  ws.batch = int(batch);
  // A caller may have written its input straight into ws.input (QCritic's concatenation does);
  // otherwise one memcpy when x is contiguous, as it usually is.
  if (x.data() != ws.input.data()) {
    if (x.outerStride() == x.rows())
      std::copy_n(x.data(), x.rows() * batch, ws.input.data());
    else
      ws.input.leftCols(batch) = x;
  }
  Mat<T>* src = &ws.input;
  int src_rows = input_dim_;
  for (size_t i = 0; i < layers_.size(); ++i) {
    Mat<T>* dst = &ws.outputs[ws.output_of[i]];
    auto in = src->topLeftCorner(src_rows, batch);
    auto out = dst->topLeftCorner(dims_[i], batch);
    if (auto* l = std::get_if<Linear<T>>(&layers_[i])) {
      // A ReLU working in place on this layer's output is applied in the same pass as the bias.
      const bool relu_follows = i + 1 < layers_.size() && ws.output_of[i + 1] == ws.output_of[i] &&
                                std::holds_alternative<Activation>(layers_[i + 1]) &&
                                std::get<Activation>(layers_[i + 1]) == Activation::ReLU;
      if (relu_follows) {
        l->forward_relu(in, out);
        ++i;
      } else {
        l->forward(in, out);
      }
    } else if (auto* c = std::get_if<Conv2d<T>>(&layers_[i])) {
      c->forward(in, out, ws.conv[i]);
    } else {
      if (dst != src) out = in;
      activation_forward<T>(std::get<Activation>(layers_[i]), out);
    }
    src = dst;
    src_rows = dims_[i];
  }
  return src->topLeftCorner(src_rows, batch);
}

template <typename T>
void Sequential<T>::backward(Workspace& ws, const ConstMatRef<T>& dy) {
  backward_impl(ws, dy, nullptr);
}

template <typename T>
void Sequential<T>::backward(Workspace& ws, const ConstMatRef<T>& dy, MatRef<T> dx) {
  if (dx.rows() != input_dim_ || dx.cols() != ws.batch)
    fail("Sequential::backward: dx is ", dx.rows(), "x", dx.cols(), ", expected ", input_dim_, "x", ws.batch);
  if (layers_.empty()) {
    dx = dy;
    return;
  }
  backward_impl(ws, dy, &dx);
}

template <typename T>
void Sequential<T>::backward_impl(Workspace& ws, const ConstMatRef<T>& dy, MatRef<T>* dx) {
  const Eigen::Index batch = ws.batch;
  if (batch <= 0 || ws.output_of.size() != layers_.size()) fail("Sequential::backward: no forward() on this workspace");
  if (dy.rows() != output_dim_ || dy.cols() != batch)
    fail("Sequential::backward: dy is ", dy.rows(), "x", dy.cols(), ", expected ", output_dim_, "x", batch);
  Mat<T>* buffers[2] = {&ws.grad_a, &ws.grad_b};
  int current = -1;  // which buffer holds dL/d(output of layer i); -1: the caller's dy
  for (size_t i = layers_.size(); i-- > 0;) {
    const bool first = i == 0;
    if (first && !dx) {
      // Only parameter gradients are left to compute: no dL/dx for layer 0.
      if (std::holds_alternative<Activation>(layers_[i])) return;
    }
    const int in_rows = first ? input_dim_ : dims_[i - 1];
    Mat<T>* in_buf = first ? &ws.input : &ws.outputs[ws.output_of[i - 1]];
    const ConstMatRef<T> g = current < 0 ? ConstMatRef<T>(dy) : ConstMatRef<T>(buffers[current]->topLeftCorner(dims_[i], batch));
    // Activations write in place; parametric layers need the other buffer (GEMM may not alias).
    const int target = std::holds_alternative<Activation>(layers_[i]) ? std::max(current, 0) : (current == 0 ? 1 : 0);
    auto target_block = buffers[target]->topLeftCorner(in_rows, batch);
    MatRef<T> target_ref(target_block);
    MatRef<T>* out = first ? dx : &target_ref;
    if (auto* l = std::get_if<Linear<T>>(&layers_[i])) {
      // Below a ReLU (whose output is this layer's input), that ReLU's backward is done in the
      // same product, and the loop goes on below the ReLU: the buffer is the one the ReLU would
      // have written in place, or the caller's dx when the ReLU is the first layer.
      const bool relu_below = !first && std::holds_alternative<Activation>(layers_[i - 1]) &&
                              std::get<Activation>(layers_[i - 1]) == Activation::ReLU;
      if (relu_below) {
        const auto x = in_buf->topLeftCorner(in_rows, batch);
        MatRef<T>* below = (i - 1 == 0) ? dx : &target_ref;
        if (below) l->backward_through_relu(x, g, *below);
        else l->backward(x, g, nullptr);  // only the parameter gradients are asked for
        current = target;
        --i;  // the ReLU is done
        continue;
      }
      l->backward(in_buf->topLeftCorner(in_rows, batch), g, out);
    } else if (auto* c = std::get_if<Conv2d<T>>(&layers_[i])) {
      c->backward(g, out, ws.conv[i]);
    } else {
      const auto y = ws.outputs[ws.output_of[i]].topLeftCorner(dims_[i], batch);
      activation_backward<T>(std::get<Activation>(layers_[i]), y, g, *out);
    }
    current = target;
  }
}

template <typename T>
void Sequential<T>::save(ArchiveWriter& out, const std::string& prefix) const {
  out.put_string(prefix + "architecture", describe());
  for (size_t i = 0; i < layers_.size(); ++i) {
    const std::string key = cat(prefix, "layer", i);
    auto put = [&](const auto& w, const auto& b, std::vector<int64_t> wshape) {
      const Mat<T> row_major = w.transpose();  // column-major of W^T = row-major of W
      out.put_array<T>(key + ".weight", row_major.data(), std::move(wshape));
      out.put_array<T>(key + ".bias", b.data(), {int64_t(b.size())});
    };
    if (auto* l = std::get_if<Linear<T>>(&layers_[i])) {
      put(l->weight, l->bias, {l->out_features(), l->in_features()});
    } else if (auto* c = std::get_if<Conv2d<T>>(&layers_[i])) {
      const auto& s = c->spec();
      put(c->weight, c->bias, {s.out_channels, s.in_channels, s.kernel, s.kernel});
    }
  }
}

template <typename T>
void Sequential<T>::load(const ArchiveReader& in, const std::string& prefix) {
  // Check every entry before touching a parameter, so a failed load leaves the network intact.
  struct Pending {
    std::string key;
    std::vector<int64_t> shape;
  };
  std::vector<Pending> pending;
  for (size_t i = 0; i < layers_.size(); ++i) {
    const std::string key = cat(prefix, "layer", i);
    std::vector<int64_t> wshape;
    if (auto* l = std::get_if<Linear<T>>(&layers_[i])) wshape = {l->out_features(), l->in_features()};
    else if (auto* c = std::get_if<Conv2d<T>>(&layers_[i]))
      wshape = {c->spec().out_channels, c->spec().in_channels, c->spec().kernel, c->spec().kernel};
    else continue;
    const std::vector<int64_t> bshape = {wshape[0]};
    for (const auto& [k, expected] : {std::pair{key + ".weight", wshape}, std::pair{key + ".bias", bshape}}) {
      if (!in.has(k)) fail(in.source_name(), ": layer ", i, " (", k, ") is missing; the network is ", describe());
      const auto got = in.shape(k);
      if (got != expected)
        fail(in.source_name(), ": layer ", i, " entry '", k, "' has shape ", shape_text(got), ", this network needs ",
             shape_text(expected));
      pending.push_back({k, expected});
    }
  }
  if (in.has(cat(prefix, "layer", layers_.size(), ".weight")))
    fail(in.source_name(), ": the saved network has more layers than this one (", describe(), ")");
  if (in.has(prefix + "architecture") && in.get_string(prefix + "architecture") != describe())
    fail(in.source_name(), ": saved architecture '", in.get_string(prefix + "architecture"), "' differs from '", describe(), "'");

  Vec<T> loaded = params_;
  size_t next = 0;
  for (size_t i = 0; i < layers_.size(); ++i) {
    Eigen::Index rows = 0, cols = 0;
    if (auto* l = std::get_if<Linear<T>>(&layers_[i])) rows = l->out_features(), cols = l->in_features();
    else if (auto* c = std::get_if<Conv2d<T>>(&layers_[i])) rows = c->spec().out_channels, cols = c->spec().patch_size();
    else continue;
    Mat<T> transposed(cols, rows);
    in.get_array<T>(pending[next].key, transposed.data(), pending[next].shape);
    MatMap<T>(loaded.data() + offsets_[i], rows, cols) = transposed.transpose();
    ++next;
    in.get_array<T>(pending[next].key, loaded.data() + offsets_[i] + rows * cols, pending[next].shape);
    ++next;
  }
  params_ = loaded;
  rebind();
}

template <typename T>
Sequential<T> make_mlp(int input_dim, const std::vector<int>& hidden, int output_dim, Activation hidden_act,
                       Activation output_act) {
  Sequential<T> net(input_dim);
  for (int h : hidden) net.linear(h).activation(hidden_act);
  net.linear(output_dim);
  if (output_act != Activation::Identity) net.activation(output_act);
  return net;
}

template <typename T>
Sequential<T> make_conv_net(const Conv2dSpec& conv, const std::vector<int>& hidden, int output_dim, Activation act) {
  Sequential<T> net(conv.input_size());
  net.conv2d(conv).activation(act);
  for (int h : hidden) net.linear(h).activation(act);
  net.linear(output_dim);
  return net;
}

template class Sequential<float>;
template class Sequential<double>;
template Sequential<float> make_mlp<float>(int, const std::vector<int>&, int, Activation, Activation);
template Sequential<double> make_mlp<double>(int, const std::vector<int>&, int, Activation, Activation);
template Sequential<float> make_conv_net<float>(const Conv2dSpec&, const std::vector<int>&, int, Activation);
template Sequential<double> make_conv_net<double>(const Conv2dSpec&, const std::vector<int>&, int, Activation);

}  // namespace rlrepro::nn
