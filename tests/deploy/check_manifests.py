#!/usr/bin/env python3
"""The deployment files hold together: the Kubernetes manifests (deploy/kubernetes) and the
compose file (deploy/compose) parse, and what they say of each other agrees (the Indexed Job's
completions and SHARDS, the steps they run and the name the Dockerfile installs them under, the
shared volume, the merge after every shard). No cluster is needed, and none is reached.
Exit 0 when they do, 1 naming what does not, 77 when PyYAML is missing.

    check_manifests.py SOURCE_DIR
"""
import os
import re
import sys

try:
    import yaml
except ImportError:
    print("SKIPPED: no PyYAML for python3 (apt-get install python3-yaml)")
    sys.exit(77)

problems = []


def check(ok, what):
    if not ok:
        problems.append(what)
    return ok


def load(path):
    with open(path) as f:
        return [d for d in yaml.safe_load_all(f) if d is not None]


def container_steps(pod, configmap):
    """The (command + args) of each container and initContainer, checking each reads the settings."""
    steps = {}
    for kind in ("initContainers", "containers"):
        for c in pod.get(kind, []):
            steps[c["name"]] = c.get("command", []) + c.get("args", [])
            refs = [e.get("configMapRef", {}).get("name") for e in c.get("envFrom", [])]
            check(configmap in refs, f"container {c['name']} does not read the ConfigMap {configmap}")
    return steps


def reports_claim(pod, reports, where):
    """The claim mounted at the folder REPORTS is in, checked in every container."""
    volumes = {v["name"]: v.get("persistentVolumeClaim", {}).get("claimName") for v in pod.get("volumes", [])}
    claims = set()
    for c in pod.get("initContainers", []) + pod.get("containers", []):
        mounts = [m for m in c.get("volumeMounts", []) if reports == m["mountPath"] or
                  reports.startswith(m["mountPath"].rstrip("/") + "/")]
        if check(len(mounts) == 1, f"{where}: container {c['name']} mounts nothing at {reports}"):
            claims.add(volumes.get(mounts[0]["name"]))
    check(len(claims) == 1, f"{where}: its containers do not share one volume for the reports")
    return claims.pop() if claims else None


def main(src):
    with open(os.path.join(src, "Dockerfile")) as f:
        m = re.search(r"^COPY deploy/montecarlo-shards\.sh /usr/local/bin/(\S+)$", f.read(), re.M)
    if not check(m, "the Dockerfile does not install deploy/montecarlo-shards.sh"):
        return
    step = m.group(1)

    kdir = os.path.join(src, "deploy", "kubernetes")
    kust = load(os.path.join(kdir, "kustomization.yaml"))[0]
    manifests = sorted(f for f in os.listdir(kdir) if f.endswith(".yaml") and f != "kustomization.yaml")
    check(sorted(kust["resources"]) == manifests, f"kustomization.yaml lists {kust['resources']}, the folder has {manifests}")
    docs = [d for f in manifests for d in load(os.path.join(kdir, f))]
    by_kind = {}
    for d in docs:
        check({"apiVersion", "kind", "metadata"} <= set(d), f"a manifest lacks apiVersion, kind or metadata: {d}")
        by_kind.setdefault(d["kind"], []).append(d)
    check(sorted(by_kind) == ["ConfigMap", "Job", "PersistentVolumeClaim"], f"kinds {sorted(by_kind)}")
    config = by_kind["ConfigMap"][0]
    settings = config["data"]
    check(all(isinstance(v, str) for v in settings.values()), "ConfigMap values must all be strings")
    shards, runs = int(settings["SHARDS"]), int(settings["RUNS"])
    check(1 <= shards <= runs, f"SHARDS {shards} and RUNS {runs}: need 1 <= SHARDS <= RUNS")
    pvc = by_kind["PersistentVolumeClaim"][0]["metadata"]["name"]
    jobs = {j["metadata"]["name"]: j for j in by_kind["Job"]}
    image = kust["images"][0]["name"]

    indexed = [j for j in jobs.values() if j["spec"].get("completionMode") == "Indexed"]
    if check(len(indexed) == 1, "there must be one Indexed Job (the shards)"):
        spec = indexed[0]["spec"]
        check(spec["completions"] == shards, f"the Indexed Job has {spec['completions']} completions, SHARDS is {shards}")
        check(1 <= spec.get("parallelism", 1) <= shards, "parallelism must be 1..completions")
        pod = spec["template"]["spec"]
        check(pod["restartPolicy"] in ("Never", "OnFailure"), "a Job's pods restart Never or OnFailure")
        check(container_steps(pod, config["metadata"]["name"]) == {"shard": [step, "shard"]},
              f"the Indexed Job must run `{step} shard` in one container")
        check(reports_claim(pod, settings["REPORTS"], "the shards") == pvc, f"the shards do not write to {pvc}")
        check(all(c["image"] == image for c in pod["containers"]), f"the shards do not run the image {image}")
    merges = [j for j in jobs.values() if j not in indexed]
    if check(len(merges) == 1, "there must be one merge Job besides the Indexed Job"):
        spec = merges[0]["spec"]
        pod = spec["template"]["spec"]
        check(spec.get("completions", 1) == 1, "the merge Job runs once")
        check(container_steps(pod, config["metadata"]["name"]) == {"wait-for-shards": [step, "wait"],
                                                                  "merge": [step, "merge"]},
              f"the merge Job must wait (`{step} wait`, an initContainer) and merge (`{step} merge`)")
        check([c["name"] for c in pod.get("initContainers", [])] == ["wait-for-shards"], "the wait is an initContainer")
        check(reports_claim(pod, settings["REPORTS"], "the merge") == pvc, f"the merge does not read {pvc}")
        check(all(c["image"] == image for c in pod["containers"] + pod["initContainers"]),
              f"the merge does not run the image {image}")

    compose = load(os.path.join(src, "deploy", "compose", "montecarlo-shards.yaml"))[0]
    services = compose["services"]
    shard_services = sorted(s for s in services if s.startswith("shard-"))
    n = len(shard_services)
    check(n >= 2, "compose must run at least two shards")
    for name, s in services.items():
        env = s.get("environment", {})
        check(env.get("SHARDS") == str(n), f"compose service {name}: SHARDS is {env.get('SHARDS')}, there are {n} shards")
        check(s.get("entrypoint") == [step], f"compose service {name} must run {step}")
        check(any(v.endswith(":" + env.get("REPORTS", "?")) for v in s.get("volumes", [])),
              f"compose service {name} mounts no folder at REPORTS")
    check(sorted(services[s]["environment"].get("SHARD_INDEX") for s in shard_services) == sorted(map(str, range(n))),
          "the compose shards' SHARD_INDEX must be 0 .. shards-1")
    check(all(services[s]["command"] == ["shard"] for s in shard_services), "every compose shard runs `shard`")
    merge = services.get("merge", {})
    check(merge.get("command") == ["merge"], "compose has no merge service")
    check(merge.get("depends_on") == {s: {"condition": "service_completed_successfully"} for s in shard_services},
          "the compose merge must wait for every shard to succeed")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    try:
        main(sys.argv[1])
    except (KeyError, IndexError, TypeError, ValueError, OSError, yaml.YAMLError) as e:
        problems.append(f"{type(e).__name__}: {e}")
    for p in problems:
        print("FAILED:", p)
    if not problems:
        print("PASSED: the Kubernetes manifests and the compose file agree")
    sys.exit(1 if problems else 0)
