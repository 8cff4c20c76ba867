# kubectl apply -k deploy/kubernetes: the settings, the shared volume, the shard Job and the
# merge Job at once (the merge waits for the shards' reports). Point `images` at the registry
# the cluster pulls from; build the image from the root Dockerfile.
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - montecarlo-config.yaml
  - reports-pvc.yaml
  - montecarlo-shards.yaml
  - montecarlo-merge.yaml
images:
  - name: drm1
    newName: registry.example.org/drm1
    newTag: latest
