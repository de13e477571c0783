# Coupled CFD-vehicle reference (issue 17): case list and the default-run stage that reads the committed CFD
# histories (config `coupled.data_dir`, never OpenFOAM). The CFD target itself is workflow/rules/coupled_cfd.smk.
from sloshride.coupled import check_cases as coupled_check_cases
from sloshride.coupled_study import case_key as coupled_case_key


def coupled_cases():
    """Case names <road>/fill_<F> of config `coupled` (fills and roads checked against the configured ones)."""
    c = config["coupled"]
    cases = coupled_check_cases(c["fills"], c["roads"], configured_fills=config["fills"],
                                configured_roads=list(config["roads"]))
    names = [coupled_case_key(r, f) for f, r in cases]
    for i, key in enumerate(c["two_way"]):
        if key not in names:
            raise ValueError(f"coupled.two_way[{i}] = {key!r} is not a coupled case; cases: {', '.join(names)}")
    return names
