"""Multi-scale deformable attention (students.thinktwice.deform_attn): the op against its loop definition, the layer."""

from __future__ import annotations

import math

import pytest
import torch

from students.thinktwice.deform_attn import MSDeformAttn, multi_scale_deformable_attention, naive_multi_scale_deformable_attention

torch.set_num_threads(1)


def random_inputs(n=2, q=3, m=2, d=4, shapes=((5, 7), (3, 4)), p=3, lo=-0.2, hi=1.2, seed=0, dtype=torch.float64):
    g = torch.Generator().manual_seed(seed)
    values = [torch.randn(n, m, d, h, w, generator=g, dtype=dtype) for h, w in shapes]
    locations = lo + (hi - lo) * torch.rand(n, q, m, len(shapes), p, 2, generator=g, dtype=dtype)
    weights = torch.rand(n, q, m, len(shapes) * p, generator=g, dtype=dtype).softmax(-1).view(n, q, m, len(shapes), p)
    return values, locations, weights


def test_vectorised_op_matches_naive_loops():
    values, locations, weights = random_inputs()
    outside = ((locations < 0) | (locations > 1)).any(-1)
    assert outside.any() and (~outside).any()  # both regimes exercised (zero padding and interior)
    fast = multi_scale_deformable_attention(values, locations, weights)
    slow = naive_multi_scale_deformable_attention(values, locations, weights)
    assert fast.shape == (2, 3, 2 * 4)
    torch.testing.assert_close(fast, slow, atol=1e-5, rtol=0)


def test_pixel_centres_edges_and_outside():
    h, w, d = 3, 4, 2
    image = torch.randn(1, 1, d, h, w, dtype=torch.float64)
    one = torch.ones(1, 1, 1, 1, 1, dtype=torch.float64)

    def sample(x, y):
        loc = torch.tensor([x, y], dtype=torch.float64).view(1, 1, 1, 1, 1, 2)
        return multi_scale_deformable_attention([image], loc, one)[0, 0]

    for i, j in ((0, 0), (1, 2), (2, 3), (2, 0)):
        torch.testing.assert_close(sample((j + 0.5) / w, (i + 0.5) / h), image[0, 0, :, i, j], atol=1e-12, rtol=0)
    # halfway between two centres: their mean; on the map's left edge: half of pixel 0 (zeros outside)
    torch.testing.assert_close(sample(2.0 / w, 0.5 / h), image[0, 0, :, 0, 1:3].mean(-1), atol=1e-12, rtol=0)
    torch.testing.assert_close(sample(0.0, 1.5 / h), 0.5 * image[0, 0, :, 1, 0], atol=1e-12, rtol=0)
    assert sample(-0.5, 0.5).abs().max() == 0


def test_gradients_reach_values_locations_and_weights():
    values, locations, weights = random_inputs(n=1, q=2, m=1, d=2, shapes=((3, 4), (2, 3)), p=2, lo=0.05, hi=0.95, seed=1)
    inputs = [t.clone().requires_grad_(True) for t in (*values, locations, weights)]

    def op(v0, v1, loc, wts):
        return multi_scale_deformable_attention([v0, v1], loc, wts)

    assert torch.autograd.gradcheck(op, inputs, eps=1e-6, atol=1e-5)
    op(*inputs).sum().backward()
    for t in inputs:
        assert t.grad is not None and t.grad.abs().max() > 0


def make_layer(embed_dim=16, value_dim=6, heads=4, levels=2, points=3, seed=0):
    torch.manual_seed(seed)
    return MSDeformAttn(embed_dim, value_dim, heads=heads, levels=levels, points=points)


def layer_inputs(n=2, q=5, embed_dim=16, value_dim=6, shapes=((6, 8), (3, 4)), seed=0):
    g = torch.Generator().manual_seed(seed)
    query = torch.randn(n, q, embed_dim, generator=g)
    reference = torch.rand(n, q, len(shapes), 2, generator=g)
    maps = [torch.randn(n, value_dim, h, w, generator=g) for h, w in shapes]
    return query, reference, maps


def test_layer_shape_valid_mask_and_errors():
    layer = make_layer()
    query, reference, maps = layer_inputs()
    valid = torch.tensor([[True, False, True, True, False], [False, True, True, True, True]])
    out = layer(query, reference, maps, valid=valid)
    assert out.shape == (2, 5, 16)
    assert torch.equal(out[~valid], torch.zeros_like(out[~valid]))
    assert out[valid].abs().amin(-1).gt(0).all()
    torch.testing.assert_close(out[valid], layer(query, reference, maps)[valid])
    out.sum().backward()
    assert all(p.grad is not None for p in layer.parameters())
    assert layer.sampling_offsets.weight.grad.abs().max() > 0  # zero-initialised, but it learns

    with pytest.raises(ValueError, match=r"reference_points.*\(2, 5, 2\)"):
        layer(query, reference[:, :, 0], maps)
    with pytest.raises(ValueError, match="maps\\[1\\]"):
        layer(query, reference, [maps[0], maps[1][:, :3]])
    with pytest.raises(ValueError, match="query"):
        layer(query[..., :8], reference, maps)
    with pytest.raises(ValueError, match="valid"):
        layer(query, reference, maps, valid=valid.float())
    with pytest.raises(ValueError, match="embed_dim"):
        MSDeformAttn(10, 6, heads=4)


def test_initial_sampling_locations_fan_out_from_reference():
    layer = make_layer(heads=4, levels=2, points=3)
    query, reference, maps = layer_inputs()
    shapes = [(6, 8), (3, 4)]
    locations = layer.sampling_locations(query, reference, shapes)
    assert locations.shape == (2, 5, 4, 2, 3, 2)
    # four heads look right, down, left, up (x along the width, y down the rows), point p at p + 1 pixels
    directions = [(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0)]
    n, q = 1, 3
    for m, (dx, dy) in enumerate(directions):
        for lvl, (h, w) in enumerate(shapes):
            for p in range(3):
                expected = reference[n, q, lvl] + torch.tensor([dx * (p + 1) / w, dy * (p + 1) / h])
                torch.testing.assert_close(locations[n, q, m, lvl, p], expected, atol=1e-6, rtol=0)
    # the same for every query: at init the offsets do not depend on the query
    torch.testing.assert_close(locations - reference[:, :, None, :, None, :], (locations - reference[:, :, None, :, None, :])[:1, :1].expand_as(locations))

    # forward samples exactly there, with uniform weights over levels x points
    weights = torch.full((2, 5, 4, 2, 3), 1.0 / 6)
    values = [proj(fmap).view(2, 4, 4, *fmap.shape[-2:]) for proj, fmap in zip(layer.value_proj, maps)]
    expected = layer.output_proj(multi_scale_deformable_attention(values, locations, weights))
    torch.testing.assert_close(layer(query, reference, maps), expected)
    assert math.isclose(float(layer.attention_weights(query).detach().softmax(-1).std()), 0.0, abs_tol=1e-7)
