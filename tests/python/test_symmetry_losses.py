"""The Mirror and Proximal Symmetry Losses pinned on hand-computed cases.

Setting: 1-D observation and action, mirror f(s) = -s, g(a) = -a, policy N(w s + b, sigma)
with a fixed sigma. The bias b makes the policy asymmetric. Writing q = sigma^2:
  a'              = g(mu_old(s)) = -(w0 s + b0)
  pi_old(a'|f(s)) = peak * exp(-(2 b0)^2 / 2q)            (mu_old(f(s)) = -w0 s + b0)
  pi_old(a|s)     = peak * exp(-delta^2 / 2q)             (a = mu_old(s) + delta)
  z  = pi_old(a|s) / pi_old(a'|f(s))  = exp((4 b0^2 - delta^2) / 2q)
  x' = pi(a'|f(s)) / pi_old(a'|f(s))  = exp((4 b0^2 - (a' - mu(f(s)))^2) / 2q)
  PSL = -w * min(min(x', z), 1 + eps)
"""
import math

import pytest

torch = pytest.importorskip("torch")

from cpgwalk.rl.mirror import Mirror  # noqa: E402
from cpgwalk.rl.symmetry_losses import (PslTargets, gaussian_log_prob, mirror_symmetry_loss,  # noqa: E402
                                        proximal_symmetry_loss, psl_targets, psl_z_fractions)

SIGMA = 0.5
EPS = 0.2
MIRROR = Mirror.from_lists("flip", [0], [-1.0], [0], [-1.0])


def make_policy(w, b):
    w = torch.tensor(float(w), requires_grad=True)
    b = torch.tensor(float(b), requires_grad=True)
    log_std = torch.tensor([math.log(SIGMA)])

    def policy(obs):
        mean = w * obs + b
        return mean, log_std.expand_as(mean)
    return policy, w, b


def setup(delta, w_new, b_new, w0=0.8, b0=0.1, s=0.7):
    old, _, _ = make_policy(w0, b0)
    obs = torch.tensor([[s]])
    mean_old = w0 * s + b0
    action = torch.tensor([[mean_old + delta]])
    logp_old = gaussian_log_prob(action, *old(obs)).detach()
    targets = psl_targets(old, obs, action, logp_old, [MIRROR])
    new, w, b = make_policy(w_new, b_new)
    return targets, new, w, b, (w0, b0, s)


def by_hand(delta, w_new, b_new, w0=0.8, b0=0.1, s=0.7, weight=1.0):
    q = SIGMA ** 2
    a_sym = -(w0 * s + b0)
    mu_new_fs = -w_new * s + b_new
    z = math.exp((4 * b0 ** 2 - delta ** 2) / (2 * q))
    x = math.exp((4 * b0 ** 2 - (a_sym - mu_new_fs) ** 2) / (2 * q))
    return -weight * min(min(x, z), 1 + EPS), x, z


@pytest.mark.parametrize("delta,w_new,b_new,b0,case", [
    (0.5, 0.8, 0.1, 0.1, "z<1"),      # x' = 1 >= z: the old action's probability binds
    (0.18, 0.8, 0.12, 0.1, "1<=z<1+eps"),  # x' < z binds
    (0.0, 0.8, 0.0, 0.25, "z>=1+eps"),  # moved towards symmetry: capped at 1 + eps
    (0.0, 0.8, 0.3, 0.25, "z>=1+eps"),  # moved away: x' binds
])
def test_psl_value_matches_the_hand_computation(delta, w_new, b_new, b0, case):
    targets, new, *_ = setup(delta, w_new, b_new, b0=b0)
    loss = proximal_symmetry_loss(new, targets, EPS, weight=1.0)
    expected, x, z = by_hand(delta, w_new, b_new, b0=b0)
    group = "z<1" if z < 1 else ("1<=z<1+eps" if z < 1 + EPS else "z>=1+eps")
    assert group == case
    assert loss.item() == pytest.approx(expected, rel=1e-6)


def test_psl_gradient_where_x_binds():
    delta, w_new, b_new = 0.0, 0.75, 0.3
    targets, new, w, b, (w0, b0, s) = setup(delta, w_new, b_new)
    loss, x, z = by_hand(delta, w_new, b_new, weight=0.5)
    assert x < z and x < 1 + EPS
    proximal_symmetry_loss(new, targets, EPS, weight=0.5).backward()
    # d(-0.5 x')/d mu = -0.5 x' (a' - mu) / sigma^2; mu(f(s)) = -w s + b.
    a_sym, mu = -(w0 * s + b0), -w_new * s + b_new
    dmu = -0.5 * x * (a_sym - mu) / SIGMA ** 2
    assert b.grad.item() == pytest.approx(dmu, rel=1e-6)
    assert w.grad.item() == pytest.approx(-s * dmu, rel=1e-6)


@pytest.mark.parametrize("delta,w_new,b_new,b0,why", [
    (0.5, 0.8, 0.1, 0.1, "x' >= z: the old action's probability is the minimum"),
    (0.0, 0.8, 0.0, 0.25, "x' >= 1 + eps: clipped"),
])
def test_psl_gradient_vanishes_in_the_flat_regions(delta, w_new, b_new, b0, why):
    _, x, z = by_hand(delta, w_new, b_new, b0=b0)
    assert x >= min(z, 1 + EPS)
    targets, new, w, b, _ = setup(delta, w_new, b_new, b0=b0)
    proximal_symmetry_loss(new, targets, EPS, weight=1.0).backward()
    assert w.grad.item() == 0.0 and b.grad.item() == 0.0, why


def test_symmetric_action_comes_from_the_old_mean_not_the_sample():
    old, _, _ = make_policy(0.8, 0.1)
    obs = torch.tensor([[0.7], [-0.2]])
    logp = torch.zeros(2)
    t1 = psl_targets(old, obs, torch.tensor([[5.0], [-3.0]]), logp, [MIRROR])
    t2 = psl_targets(old, obs, torch.tensor([[0.0], [1.0]]), logp, [MIRROR])
    expected = -(0.8 * obs + 0.1)
    torch.testing.assert_close(t1.symmetric_actions[0], expected)
    torch.testing.assert_close(t2.symmetric_actions[0], expected)
    torch.testing.assert_close(t1.mirrored_obs[0], -obs)


def test_generalized_psl_is_the_mean_over_symmetries():
    identity = Mirror.from_lists("identity", [0], [1.0], [0], [1.0])
    old, _, _ = make_policy(0.8, 0.1)
    obs = torch.tensor([[0.7]])
    a = torch.tensor([[0.9]])
    logp = gaussian_log_prob(a, *old(obs)).detach()
    new, _, _ = make_policy(0.7, 0.2)
    one = proximal_symmetry_loss(new, psl_targets(old, obs, a, logp, [MIRROR]), EPS, 1.0)
    ident = proximal_symmetry_loss(new, psl_targets(old, obs, a, logp, [identity]), EPS, 1.0)
    both = proximal_symmetry_loss(new, psl_targets(old, obs, a, logp, [MIRROR, identity]), EPS, 1.0)
    assert both.item() == pytest.approx(0.5 * (one.item() + ident.item()), rel=1e-6)


def test_msl_value_and_gradient():
    # mu(s) - g(mu(f(s))) = (w s + b) + (-w s + b) = 2 b for every s: loss w (2b)^2.
    policy, w, b = make_policy(0.8, 0.1)
    obs = torch.tensor([[0.7], [-1.3], [2.0]])
    loss = mirror_symmetry_loss(policy, obs, [MIRROR], weight=3.0)
    assert loss.item() == pytest.approx(3.0 * (2 * 0.1) ** 2, rel=1e-6)
    loss.backward()
    assert b.grad.item() == pytest.approx(3.0 * 8 * 0.1, rel=1e-6)
    assert w.grad.item() == pytest.approx(0.0, abs=1e-7)


def test_mirror_rejects_bad_maps():
    with pytest.raises(ValueError, match="not a permutation"):
        Mirror.from_lists("bad", [0, 0], [1, 1], [0], [1])
    with pytest.raises(ValueError, match="signs"):
        Mirror.from_lists("bad", [1, 0], [1, 2], [0], [1])


@pytest.mark.parametrize("delta,w_new,b_new,b0,case", [
    (0.5, 0.8, 0.1, 0.1, "z<1"),
    (0.18, 0.8, 0.12, 0.1, "1<=z<1+eps"),
    (0.0, 0.8, 0.0, 0.25, "z>=1+eps"),
    (0.0, 0.8, 0.3, 0.25, "z>=1+eps"),
])
def test_psl_logs_where_z_falls_and_whether_the_loss_acts(delta, w_new, b_new, b0, case):
    targets, new, *_ = setup(delta, w_new, b_new, b0=b0)
    f = psl_z_fractions(targets, EPS)
    key = {"z<1": "psl_z_below_1", "1<=z<1+eps": "psl_z_1_to_cap", "z>=1+eps": "psl_z_above_cap"}[case]
    assert f[key] == 1.0 and sum(f.values()) == pytest.approx(1.0)
    out = {}
    proximal_symmetry_loss(new, targets, EPS, weight=1.0, out=out)
    _, x, z = by_hand(delta, w_new, b_new, b0=b0)
    assert out["psl_active"] == (1.0 if (x < z and x < 1 + EPS) else 0.0)


def test_psl_z_fractions_over_a_batch():
    # Four samples with log z = -1, 0.1, 0.5, 0 and eps 0.2 (log 1.2 = 0.18): one below 1,
    # two in [1, 1 + eps), one above.
    zero = torch.zeros(4)
    targets = PslTargets([zero[:, None]], [zero[:, None]], [torch.tensor([1.0, -0.1, -0.5, 0.0])], zero)
    f = psl_z_fractions(targets, EPS)
    assert f["psl_z_below_1"] == 0.25 and f["psl_z_1_to_cap"] == 0.5 and f["psl_z_above_cap"] == 0.25
