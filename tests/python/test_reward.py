"""A basis function registered as a reward (issue 28): rubin_scheduler's basis functions return rewards,
higher preferred; registered with reward=True, fbsched uses the negation as its cost, so a reward r and a
cost -r give the same survey; a plain registration is a cost."""
import fbsched

BFS = ["slew", "revisit", "footprint", "band_deficit", "quality"]


def _survey(bf):
    run = fbsched.simulate(config={"scheduler": {"basis_functions": BFS + [bf]}}, nights=1, seed=3)
    v = run.visits
    return list(zip(v["fieldRA"], v["fieldDec"], v["band"]))


def test_a_reward_is_the_negation_of_a_cost():
    # Prefer the zenith: as a reward, 1 / airmass (higher overhead is better); as a cost, its negation.
    fbsched.register_basis_function("zenith_reward", lambda ctx: 1.0 / ctx.airmass[ctx.cells], reward=True)
    fbsched.register_basis_function("zenith_cost", lambda ctx: -1.0 / ctx.airmass[ctx.cells])
    # The same reward taken as a cost prefers the horizon instead: a different survey.
    fbsched.register_basis_function("zenith_reward_as_cost", lambda ctx: 1.0 / ctx.airmass[ctx.cells])
    reward, cost, wrong = _survey("zenith_reward"), _survey("zenith_cost"), _survey("zenith_reward_as_cost")
    assert len(reward) > 100
    assert reward == cost
    assert reward != wrong


def test_reward_is_documented():
    doc = fbsched.register_basis_function.__doc__
    assert "reward=True" in doc and "higher preferred" in doc and "lower is preferred" in doc
