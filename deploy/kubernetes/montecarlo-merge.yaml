# The merge: an initContainer waits until every shard's report is on the volume (reports are
# written whole, by a rename), then `drm1-server montecarlo-merge --runs RUNS` joins them into
# $REPORTS/merged.json (and merged.png): the report one machine would have written, with
# wall_time_s the sum of the shards'. It refuses, and the Job fails, on shards of different
# Monte Carlos, a run in two shards or a run in none. Applied with the shards (kubectl apply
# -k), it needs no one to wait; applied after `kubectl wait --for=condition=complete
# job/drm1-montecarlo-shards`, its initContainer returns at once.
apiVersion: batch/v1
kind: Job
metadata:
  name: drm1-montecarlo-merge
  labels:
    app.kubernetes.io/name: drm1-montecarlo
    app.kubernetes.io/component: merge
spec:
  backoffLimit: 2
  # The shards' time included: a shard that never finishes fails the merge instead of
  # leaving it waiting.
  activeDeadlineSeconds: 86400
  template:
    metadata:
      labels:
        app.kubernetes.io/name: drm1-montecarlo
        app.kubernetes.io/component: merge
    spec:
      restartPolicy: Never
      securityContext:
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
      initContainers:
        - name: wait-for-shards
          image: drm1
          command: ["drm1-montecarlo-shards"]
          args: ["wait"]
          envFrom:
            - configMapRef:
                name: drm1-montecarlo
          resources:
            requests:
              cpu: 10m
              memory: 16Mi
          volumeMounts:
            - name: reports
              mountPath: /reports
      containers:
        - name: merge
          image: drm1
          command: ["drm1-montecarlo-shards"]
          args: ["merge"]
          envFrom:
            - configMapRef:
                name: drm1-montecarlo
          resources:
            requests:
              cpu: 500m
              memory: 128Mi
          volumeMounts:
            - name: reports
              mountPath: /reports
      volumes:
        - name: reports
          persistentVolumeClaim:
            claimName: drm1-montecarlo-reports
