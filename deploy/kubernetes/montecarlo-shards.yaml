# The shards: an Indexed Job, one pod per index 0 .. completions-1; Kubernetes sets
# JOB_COMPLETION_INDEX in each, and drm1-montecarlo-shards turns it into --first-run and --runs
# of `drm1-server montecarlo`, writing $REPORTS/shard-INDEX.json. A failed pod is retried with
# the same index, which flies the same runs (each run is deterministic in the seed and its
# number).
apiVersion: batch/v1
kind: Job
metadata:
  name: drm1-montecarlo-shards
  labels:
    app.kubernetes.io/name: drm1-montecarlo
    app.kubernetes.io/component: shard
spec:
  completionMode: Indexed
  completions: 10  # = SHARDS in montecarlo-config.yaml
  parallelism: 10
  backoffLimit: 6
  template:
    metadata:
      labels:
        app.kubernetes.io/name: drm1-montecarlo
        app.kubernetes.io/component: shard
    spec:
      restartPolicy: Never
      securityContext:
        # The image's user; fsGroup makes the shared volume writable by it.
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
      containers:
        - name: shard
          image: drm1
          command: ["drm1-montecarlo-shards"]
          args: ["shard"]
          envFrom:
            - configMapRef:
                name: drm1-montecarlo
          resources:
            requests:
              cpu: "2"
              memory: 256Mi
            limits:
              memory: 1Gi
          volumeMounts:
            - name: reports
              mountPath: /reports
      volumes:
        - name: reports
          persistentVolumeClaim:
            claimName: drm1-montecarlo-reports
