"""Re-aligning after an edit: the unchanged prefix of a chain is reused with the same result as aligning all
keyframes, and the quick carried chain (an editor's preview) keeps every correspondence it can."""

import numpy as np
import pytest

from shapes_core.morph import Keyframe, Morph, align_keyframes
from shapes_core.sample_shapes import bird, fish, heart, rabbit, star
from shapes_core.settings import MorphSettings
from shapes_core.shape_space import align_chain
from shapes_core.shape_space.pose import carried_chain

N = 96


def outlines():
    return [rabbit(), fish(), star(), heart()]


def edited(k):
    out = outlines()
    out[k] = bird()
    return out


@pytest.mark.parametrize("k", [0, 1, 2, 3])
def test_a_reused_prefix_gives_exactly_the_full_alignment(k):
    old = align_chain(outlines(), N)
    full = align_chain(edited(k), N)
    reused = align_chain(edited(k), N, reuse=(old, k))
    np.testing.assert_array_equal(reused.params, full.params)
    np.testing.assert_array_equal(reused.q, full.q)
    np.testing.assert_array_equal(reused.angles, full.angles)


@pytest.mark.parametrize("k", [0, 1])
def test_the_carried_chain_is_exact_up_to_the_keyframe_after_the_edit_and_close_after(k):
    old = align_chain(outlines(), N)
    full = align_chain(edited(k), N)
    quick = carried_chain(old, edited(k), k, N)
    np.testing.assert_array_equal(quick.params[: k + 2], full.params[: k + 2])
    later = slice(k + 2, None)
    assert np.all(np.diff(quick.params[later], axis=1) > 0)
    assert np.all(quick.values[later] > full.values[later] - 0.05)  # nearly as good a match as realigning


def test_carrying_an_unchanged_chain_gives_it_back():
    old = align_chain(outlines(), N)
    quick = carried_chain(old, outlines(), 0, N)
    np.testing.assert_allclose(quick.params, old.params, atol=1e-12)
    np.testing.assert_allclose(quick.q, old.q, atol=1e-9)


def test_a_quick_morph_skips_only_the_untangling():
    kfs = [Keyframe(o) for o in outlines()]
    settings = MorphSettings(n_samples=N, detail=False)
    chain = align_keyframes(kfs, settings)
    exact = Morph(kfs, settings, alignment=chain)
    quick = Morph(kfs, settings, alignment=chain, untangle=False)
    np.testing.assert_array_equal(quick.velocity_scale, np.ones(4))
    np.testing.assert_allclose(
        quick.outlines(exact.times), exact.outlines(exact.times), atol=1e-6
    )  # both pass the keyframes
