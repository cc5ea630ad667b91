// Batch leaf updates of an OcTree (am_mapping/ray_batch.h).
#include "am_mapping/ray_batch.h"

#include <algorithm>
#include <array>
#include <limits>
#include <stdexcept>

namespace am_mapping {

void sortLeafUpdates(std::vector<uint64_t>* codes, std::vector<uint64_t>* buffer) {
  std::vector<uint64_t>& a = *codes;
  if (a.size() < 2) return;
  uint64_t all_or = 0, all_and = ~uint64_t(0);
  for (const uint64_t c : a) {
    all_or |= c;
    all_and &= c;
  }
  const uint64_t varying = all_or ^ all_and;  // digits without a varying bit need no pass
  constexpr int kDigitBits = 11;
  constexpr uint64_t kMask = (uint64_t(1) << kDigitBits) - 1;
  buffer->resize(a.size());
  std::vector<uint64_t>& b = *buffer;
  std::array<uint32_t, kMask + 1> count;
  for (int shift = 0; shift < 64; shift += kDigitBits) {
    if (((varying >> shift) & kMask) == 0) continue;
    count.fill(0);
    for (const uint64_t c : a) ++count[(c >> shift) & kMask];
    uint32_t sum = 0;
    for (uint32_t& n : count) {
      const uint32_t here = n;
      n = sum;
      sum += here;
    }
    for (const uint64_t c : a) b[count[(c >> shift) & kMask]++] = c;
    a.swap(b);
  }
}

namespace {

constexpr unsigned kTreeDepth = 16;

/// The address of a node's children array, for prefetching only (OctoMap keeps the member
/// protected; a pointer to it formed in a derived class may be applied to any node).
struct ChildrenOf : octomap::OcTreeNode {
  static const void* address(const octomap::OcTreeNode* n) { return n->*(&ChildrenOf::children); }
};

/// One pass applying sorted codes (see applyLeafUpdates), depth first, in the tree's order:
/// pruned nodes are expanded when an update changes a voxel below them, missing nodes created,
/// voxels updated, and on the way back every node below which something changed is recomputed
/// or pruned, as OcTree::updateNodeRecurs does. A node's children are fetched together before
/// any of them is visited (the nodes, then their children arrays, then at depth 15 the voxels),
/// so that their cache misses overlap instead of following one another.
class BatchPass {
 public:
  BatchPass(octomap::OcTree* tree, const std::vector<uint64_t>& codes, std::vector<float>* values)
      : tree_(*tree),
        codes_(codes.data()),
        values_(values->data()),
        hit_(tree->getProbHitLog()),
        miss_(tree->getProbMissLog()),
        min_(tree->getClampingThresMinLog()),
        max_(tree->getClampingThresMaxLog()) {}

  /// Applies codes [b, e), all below `node` at `depth`. True when the node was created or
  /// pruned or its log-odds changed: only then can its parent's value or prunability change
  /// (the parent's value is its children's maximum, and it is never prunable before: updateNode
  /// prunes eagerly; an unpruned collapsible parent left by lazy writers stays unprunable once
  /// a child has children).
  bool apply(octomap::OcTreeNode* node, unsigned depth, bool created, uint32_t b, uint32_t e) {
    const float before = node->getLogOdds();
    if (!created && !tree_.nodeHasChildren(node)) {
      // A pruned node standing for all voxels below it: expanded only if an update changes one.
      bool any_change = false;
      for (uint32_t i = b; i < e && !any_change; ++i) any_change = changes(before, codes_[i] & 1u);
      if (!any_change) {
        std::fill(values_ + b, values_ + e, before);
        return false;
      }
      tree_.expandNode(node);
    }
    Children ch;
    split(node, depth, b, e, &ch);
    bool changed = false;
    if (depth + 1 == kTreeDepth) {
      for (int r = 0; r < ch.runs; ++r) changed |= applyLeaf(ch.node[r], ch.begin[r]) || ch.created[r];
    } else {
      for (int r = 0; r < ch.runs; ++r)
        if (!ch.created[r])
          if (const void* a = ChildrenOf::address(ch.node[r])) __builtin_prefetch(a);
      for (int r = 0; r < ch.runs; ++r)
        changed |= apply(ch.node[r], depth + 1, ch.created[r], ch.begin[r], ch.begin[r + 1]);
    }
    if (!changed) return created;
    return updateFromChildren(node, depth + 1 == kTreeDepth) || created || node->getLogOdds() != before;
  }

 private:
  /// The children of one node that have codes: runs of codes per child, in child order.
  struct Children {
    int runs{0};
    uint32_t begin[9];
    octomap::OcTreeNode* node[8];
    bool created[8];
  };

  bool changes(float v, bool hit) const { return hit ? v < max_ : v > min_; }

  /// Splits codes [b, e) by child of `node` (depth `depth`), creating missing children and
  /// prefetching the existing ones.
  void split(octomap::OcTreeNode* node, unsigned depth, uint32_t b, uint32_t e, Children* ch) {
    const unsigned shift = 1 + 3 * (kTreeDepth - 1 - depth);
    for (uint32_t i = b; i < e; ++ch->runs) {
      const uint64_t prefix = codes_[i] >> shift;  // this node's path + the child index
      uint32_t j = e;
      if ((codes_[e - 1] >> shift) != prefix) {
        j = i + 1;
        while ((codes_[j] >> shift) == prefix) ++j;
      }
      const unsigned c = unsigned(prefix & 7u);
      const bool exists = tree_.nodeChildExists(node, c);
      octomap::OcTreeNode* child = exists ? tree_.getNodeChild(node, c) : tree_.createNodeChild(node, c);
      if (exists) __builtin_prefetch(child);
      ch->begin[ch->runs] = i;
      ch->node[ch->runs] = child;
      ch->created[ch->runs] = !exists;
      i = j;
    }
    ch->begin[ch->runs] = e;
    // At depth 15 every existing child is read on the way back (the maximum), touched or not.
    if (depth + 1 == kTreeDepth)
      for (unsigned c = 0; c < 8; ++c)
        if (tree_.nodeChildExists(node, c)) __builtin_prefetch(tree_.getNodeChild(node, c));
  }

  /// OccupancyOcTreeBase::updateNodeLogOdds (add, then clamp), inline: it is virtual.
  bool applyLeaf(octomap::OcTreeNode* node, uint32_t i) {
    const bool hit = codes_[i] & 1u;
    float v = node->getLogOdds();
    const bool change = changes(v, hit);
    if (change) {
      v += hit ? hit_ : miss_;
      v = v < min_ ? min_ : v > max_ ? max_ : v;
      node->setLogOdds(v);
    }
    values_[i] = v;
    return change;
  }

  /// In one pass over the children: prunes the node (true) when its 8 children are equal
  /// leaves, else sets it to their maximum log-odds (OcTreeNode::updateOccupancyChildren).
  bool updateFromChildren(octomap::OcTreeNode* node, bool children_are_leaves) {
    float max = -std::numeric_limits<float>::max(), first = 0.0f;
    bool collapsible = true;
    for (unsigned c = 0; c < 8; ++c) {
      if (!tree_.nodeChildExists(node, c)) {
        collapsible = false;
        continue;
      }
      const float v = tree_.getNodeChild(node, c)->getLogOdds();
      if (v > max) max = v;
      if (c == 0) first = v;
      else collapsible = collapsible && v == first;
    }
    if (collapsible && !children_are_leaves)
      for (unsigned c = 0; c < 8 && collapsible; ++c) collapsible = !tree_.nodeHasChildren(tree_.getNodeChild(node, c));
    if (collapsible && tree_.pruneNode(node)) return true;
    node->setLogOdds(max);
    return false;
  }

  octomap::OcTree& tree_;
  const uint64_t* codes_;
  float* values_;
  const float hit_, miss_, min_, max_;
};

}  // namespace

void applyLeafUpdates(octomap::OcTree* tree, const std::vector<uint64_t>& codes, std::vector<float>* values) {
  if (tree->getTreeDepth() != kTreeDepth) throw std::logic_error("applyLeafUpdates: OcTree depth is not 16");
  if (codes.size() >= (size_t(1) << 32)) throw std::length_error("applyLeafUpdates: too many codes");
  values->resize(codes.size());
  if (codes.empty()) return;
  size_t first = 0;
  if (tree->getRoot() == nullptr) {
    // No public way to create the root but an ordinary update: the first code does it.
    const octomap::OcTreeNode* leaf = tree->updateNode(keyOfLeafUpdate(codes[0]), bool(codes[0] & 1u), false);
    (*values)[0] = leaf->getLogOdds();
    first = 1;
  }
  if (first < codes.size())
    BatchPass(tree, codes, values).apply(tree->getRoot(), 0, false, uint32_t(first), uint32_t(codes.size()));
}

}  // namespace am_mapping
